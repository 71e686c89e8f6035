"""Post-processing of cubesat_adcs mission bags: the report's figures and the mission's numbers.

Modules:
  config   -- the project's YAML configuration (inertia, limits, epoch, orbit period).
  bagio    -- one pass over a bag into numpy arrays (needs only rosbag, not the workspace).
  metrics  -- pure functions on arrays (rotation angle, statistics, tick coverage, intervals),
              the registry's modes and the generated messages' constants.
  analysis -- one bag: its mission metrics and per-tick error angles from adcs_bag_metrics
              (the C++ MissionStatistics, the keys of adcs_sim --summary-json; --series), the
              figures' other series and the bag's own numbers (ticks, topics, lockstep,
              recording) from bagio and metrics; the report's reference numbers
              (adcs_bag_metrics --report-reference).
  figures  -- matplotlib (Agg) figures.
  report   -- metrics.json and summary.md.
  cli      -- the `scripts/analyze` command line.
"""
