"""The campaign database DIR/campaign.sqlite (sqlite3, written by the driver only).

Tables
  meta        key -> JSON value: spec (normalised JSON), spec_yaml, adcs_sim path and
              sha256, base_config_sha256, run_timeout_s, runs_requested, created_utc, ...
  base_files  the base configuration snapshot (name, content)
  runs        one row per run: run_id, seed, status (OK | FAILED), error, failure (run |
              metrics | timeout | engine: runner.FAILURE_KINDS), wall_s
              (task, incl. config generation), sim_wall_s (adcs_sim process), host,
              finished_utc; in_* the dispersed inputs as generated (vectors flattened to
              _x/_y/_z, _11.._33 or _1.._n), used_* what the truth used (from --config-out,
              key path with '/' -> '__'), then every scalar metric of --summary-json and the
              derived peak_wheel_momentum_fraction. Columns appear as values do (ALTER TABLE).
  run_blobs   per run: overrides_yaml, summary_json, config_out_json, log (adcs_sim stderr)

Every finished run is committed at once (WAL journal), so an interrupted campaign loses at
most the runs in flight and `--resume` skips what is stored (but for the runs that did not
run or timed out: runner.RETRIED).
"""

import datetime
import json
import os
import re
import sqlite3

from .baseconfig import BaseConfig
from .errors import CampaignError

DB_NAME = 'campaign.sqlite'
FIXED = (('run_id', 'INTEGER PRIMARY KEY'), ('seed', 'INTEGER'), ('status', 'TEXT'),
         ('error', 'TEXT'), ('failure', 'TEXT'), ('wall_s', 'REAL'), ('sim_wall_s', 'REAL'),
         ('host', 'TEXT'), ('finished_utc', 'TEXT'))
TIMING = ('wall_s', 'sim_wall_s', 'host', 'finished_utc')  # differ between identical runs
BLOBS = ('overrides_yaml', 'summary_json', 'config_out_json', 'log')


def _safe(name):
    return re.sub(r'[^A-Za-z0-9_]', '_', name)


class Store(object):
    """DIR/campaign.sqlite; create=True makes the tables (an existing database is kept)."""

    def __init__(self, directory, create=False):
        self.path = os.path.join(directory, DB_NAME)
        if not create and not os.path.exists(self.path):
            raise CampaignError('%s: no campaign database %s' % (directory, DB_NAME))
        self.db = sqlite3.connect(self.path)
        self.db.execute('PRAGMA journal_mode=WAL')
        self.db.execute('PRAGMA synchronous=NORMAL')
        if create:
            self._create()
        self._columns = [r[1] for r in self.db.execute('PRAGMA table_info(runs)')]
        if not self._columns:
            raise CampaignError('%s: not a campaign database (no runs table)' % self.path)

    def _create(self):
        self.db.execute('CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)')
        self.db.execute('CREATE TABLE IF NOT EXISTS base_files (name TEXT PRIMARY KEY, '
                        'content BLOB)')
        self.db.execute('CREATE TABLE IF NOT EXISTS runs (%s)'
                        % ', '.join('"%s" %s' % c for c in FIXED))
        self.db.execute('CREATE TABLE IF NOT EXISTS run_blobs (run_id INTEGER PRIMARY KEY, %s)'
                        % ', '.join('"%s" TEXT' % b for b in BLOBS))
        self.db.commit()

    def close(self):
        self.db.close()

    # -- meta and base configuration --
    def set_meta(self, **values):
        for k, v in values.items():
            self.db.execute('INSERT OR REPLACE INTO meta VALUES (?, ?)', (k, json.dumps(v)))
        self.db.commit()

    def meta(self, key, default=None):
        r = self.db.execute('SELECT value FROM meta WHERE key = ?', (key,)).fetchone()
        return default if r is None else json.loads(r[0])

    def save_base(self, base):
        self.db.executemany('INSERT OR REPLACE INTO base_files VALUES (?, ?)',
                            sorted(base.files.items()))
        self.db.commit()

    def load_base(self):
        files = dict(self.db.execute('SELECT name, content FROM base_files'))
        if not files:
            raise CampaignError('%s: no base configuration stored' % self.path)
        return BaseConfig({k: bytes(v) for k, v in files.items()})

    # -- runs --
    def finished_ids(self):
        return set(r[0] for r in self.db.execute('SELECT run_id FROM runs'))

    def _ensure_columns(self, row):
        """New columns without a declared type: sqlite then keeps each value as given."""
        for name in row:
            if name not in self._columns:
                self.db.execute('ALTER TABLE runs ADD COLUMN "%s"' % name)
                self._columns.append(name)

    def add_run(self, row, blobs):
        """Store one finished run (replacing an earlier row of the same id) and commit."""
        row = {_safe(k): v for k, v in row.items()}
        row['finished_utc'] = datetime.datetime.utcnow().strftime('%Y-%m-%dT%H:%M:%S')
        self._ensure_columns(row)
        names = list(row)
        self.db.execute('INSERT OR REPLACE INTO runs (%s) VALUES (%s)'
                        % (', '.join('"%s"' % n for n in names), ', '.join('?' * len(names))),
                        [row[n] for n in names])
        self.db.execute('INSERT OR REPLACE INTO run_blobs (run_id, %s) VALUES (?, %s)'
                        % (', '.join(BLOBS), ', '.join('?' * len(BLOBS))),
                        [row['run_id']] + [blobs.get(b) for b in BLOBS])
        self.db.commit()

    def rows(self):
        """Every run as a dict (column -> value), by run id."""
        cur = self.db.execute('SELECT * FROM runs ORDER BY run_id')
        names = [d[0] for d in cur.description]
        return [dict(zip(names, r)) for r in cur]

    def blobs(self, run_id):
        cur = self.db.execute('SELECT %s FROM run_blobs WHERE run_id = ?' % ', '.join(BLOBS),
                              (run_id,))
        r = cur.fetchone()
        return None if r is None else dict(zip(BLOBS, r))

    def table(self):
        """The results without timing and host: {run_id: {column: value}} (None dropped), what
        must be identical between engines, worker counts and resumed campaigns."""
        return {r['run_id']: {k: v for k, v in r.items() if k not in TIMING and v is not None}
                for r in self.rows()}
