# Sensor plugins.
