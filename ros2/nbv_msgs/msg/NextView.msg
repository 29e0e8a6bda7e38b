# Where to look next (docs/guidance.md): vin_scorer's recommendation for a snippet, valid or not
# (never silence: reason says why there is none); disposed with its snippet. A guide shows the
# newest snippet's.
string scene_id  # @key
int32 snippet_id  # @key
Header header
int64 timestamp_us  # the snippet's last frame: the recording time it is for
bool valid
string reason  # "" when valid
ViewOption best  # unset when not valid
ViewOption[] alternatives  # the next best, at most 3
int32 candidates_drawn
int32 candidates_kept
string[] rejection_reasons  # reasons that rejected draws, in code order
int32[] rejection_counts  # how many each
string model_id
float64 latency_ms  # from the snippet's publication to this recommendation
