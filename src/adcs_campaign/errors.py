"""The campaign's exceptions: each message names the offending key, file or flag."""


class CampaignError(Exception):
    """Something stops the campaign before or between runs (missing adcs_sim, bad DIR)."""


class SpecError(CampaignError):
    """The campaign spec is invalid; the message starts with the dotted key, e.g.
    `dispersions.inertia_principal_kgm2.sigma: must be non-negative, got -0.1`."""

    def __init__(self, key, message):
        self.key = key
        super().__init__('%s: %s' % (key, message) if key else message)


class EngineFailure(CampaignError):
    """Some runs did not run (the engine failed: see runner.FAILURE_KINDS['engine']); the
    message counts them and gives the reasons."""
