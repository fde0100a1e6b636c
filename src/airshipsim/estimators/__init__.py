"""The estimators room: filters that turn the sensors' measurements into the estimates a law
sees (``altitude``: GPS and barometer fused).  The wind filter is ``wind/estimator.py``; the
loop's navigation block (``sim/blocks/navigation.py``) selects among them."""
