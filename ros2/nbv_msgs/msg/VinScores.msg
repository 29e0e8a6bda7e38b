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
# With a focus on the scene (nbv/focus): the entity the scores are for (model_id then names the
# entity model, and the scene model's after a '+' when the focus mixes it in).
bool focused
int64 focus_entity_uid  # 0 when not focused
