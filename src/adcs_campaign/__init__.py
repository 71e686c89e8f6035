"""adcs_campaign: Monte Carlo campaigns of the cubesat_adcs mission with adcs_sim.

The truth (plant) is dispersed, the flight software keeps its nominal configuration; each
run's inputs come from the campaign seed and the run id alone, so any engine (a local pool,
a Dask cluster) gives the same table, an interrupted campaign resumes, and any run can be
rerun bit for bit.

Modules:
  spec          -- the campaign spec (YAML): loading and validation, errors naming the key
  distributions -- normal / uniform / log_uniform / uniform_rotation
  dispersions   -- the dispersed parameters and one run's inputs (overrides file)
  rotations     -- rotation helpers (numpy)
  baseconfig    -- the base configuration snapshot and its leaves
  runner        -- one adcs_sim run (worker side) and its evaluation into a row (driver side)
  engines       -- embedded pool, Dask LocalCluster, existing Dask cluster (how to set one up)
  storage       -- DIR/campaign.sqlite
  requirements  -- requirement parsing and verdicts (Clopper-Pearson confidence)
  report        -- report.md, summary.json, figures
  campaign      -- the driver: run / resume / rerun
  progress      -- the progress line
  cli           -- scripts/adcs_campaign
"""

__version__ = '0.1.0'
