"""rgbd_people_tracking_tooling: what tests, measures and demonstrates rgbd_people_tracking, not
part of the product (not installed unless the package is built with -DINSTALL_TOOLING=ON).

  harness       scenario renderer, bag writer, CLEAR MOT evaluator, plots, synthetic_sensor and
                record_tracks nodes
  architecture  ROS graphs started from Python on one host or several network-namespace hosts,
                bandwidth / latency probes, the architecture benchmark (Tables 1, 2 and 5)
  simulation    the follower's closed-loop test bed: simulated differential-drive base, scripted
                people and an idealised tracker, the kinematic loop, the pass criteria
  demo, accuracy_benchmark   `make demo` and `make bench-accuracy`
  atomic_files  write-to-temporary-then-rename output files
Its PyPI dependencies are dependencies/requirements-tooling.txt."""
