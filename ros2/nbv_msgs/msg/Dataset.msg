# What sensor_replay will publish: scenes and their snippet counts; complete once all are out.
string source  # @key
Header header
string[] scene_ids
int32[] snippets_per_scene
string[] skipped_scenes  # unreadable scenes, with the reason after ": "
bool complete  # every snippet is stored or reported
bool all_published  # every scene and snippet of the dataset is out
