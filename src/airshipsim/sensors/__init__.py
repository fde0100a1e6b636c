"""The sensors room: measurement models, each with its own table, noise, bias, rate and random
stream (``barometer``), and when a sensor samples and which stream it draws from (``sampling``).
The loop's sensors block (``sim/blocks/sensors.py``) reads them."""
