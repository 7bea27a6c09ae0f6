# The referee's ground truth and measures: free space, surface samples,
# observability, coverage.
surfscout_add_subsystem(eval PUBLIC surfscout_sdk)
