# One folder per plugin library.
