"""Scenario renderer, bag writer and CLEAR MOT evaluator (importable without a ROS master)."""
