# VIN predictions for a snippet's candidates (paper VII); published by vin_scorer.
string scene_id  # @key
int32 snippet_id  # @key
Header header
string model_id
int32 num_classes
float32[] expected_score  # per candidate, in [0, 1]
float32[] expected_rri
float32[] probabilities  # num_classes per candidate
bool[] valid
int32 best_index  # into the kept candidates, -1 if none
