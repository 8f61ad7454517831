"""The SUMO side: the lot's network (network.py), conventions (convert.py), the SUMO adapter
(adapter.py: every libsumo call of a co-simulated run; it knows no lot), the lot's mapping onto
the network (lot_mapping.py), the run's set-up (bridge.py), SUMO alone (alone.py) and SUMO's own
parking as a baseline (baseline.py). Importing this package starts nothing."""
