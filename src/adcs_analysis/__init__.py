"""Post-processing of cubesat_adcs mission bags: the report's figures and the mission's numbers.

Modules:
  config   -- the project's YAML configuration (inertia, limits, epoch, orbit period).
  bagio    -- one pass over a bag into numpy arrays (needs only rosbag, not the workspace).
  metrics  -- pure functions on arrays (error angles, statistics, tick coverage, intervals).
  analysis -- one bag: its mission metrics from adcs_bag_metrics (the C++ MissionStatistics,
              the keys of adcs_sim --summary-json), the figures' series and the bag's own
              numbers (ticks, topics, lockstep, recording) from bagio and metrics.
  figures  -- matplotlib (Agg) figures.
  report   -- metrics.json and summary.md.
  cli      -- the `scripts/analyze` command line.
"""
