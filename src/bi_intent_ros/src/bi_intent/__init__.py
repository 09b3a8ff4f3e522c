"""Bayesian Intention: features, Bayesian network, CPT learning, datasets and metrics (plain Python), with the intent, replay and keypoints nodes and the demo launch file."""
