# What one modality contributed to a posterior update.
string modality                # one of the MODALITY_ constants
bool observed                  # false: the modality was unobserved this frame and marginalised
string reason                  # why it was unobserved ("" when observed), e.g. "nose missing"
float64[] angles               # rad, per object in IntentPosterior.hypotheses order:
                               #   head: theta_i, velocity: beta_i; empty for hand orientation
float64 palm_angle             # rad, gamma between palm normal and base z (hand orientation only)
string hand_state              # hand orientation only: one of the HAND_STATE_ constants, or ""
float64[] likelihood           # per object, P(this evidence | target = object), normalised to sum 1

string MODALITY_HEAD=head
string MODALITY_HAND_ORIENTATION=hand_orientation
string MODALITY_HAND_VELOCITY=hand_velocity

string HAND_STATE_FLEXION=flexion
string HAND_STATE_NEUTRAL=neutral
string HAND_STATE_OTHER=other
