# Mode of the flight software (fsw/mode, latched; published on every change).
uint8 MODE_DETUMBLE_COARSE = 0
uint8 MODE_DETUMBLE_FINE = 1
uint8 MODE_SLEW = 2
uint8 MODE_SUN_POINTING = 3
uint8 MODE_EARTH_POINTING = 4
uint8 MODE_DESATURATION = 5
uint8 MODE_SAFE = 6

Header header               # time of the transition
uint8 mode                  # MODE_*
string mode_name            # e.g. "SUN_POINTING"
uint8 previous_mode         # MODE_* before the transition
string reason               # why the transition happened
bool commanded              # true when it came from fsw/set_mode
