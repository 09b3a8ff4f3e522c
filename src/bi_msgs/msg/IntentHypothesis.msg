# One labelled score of the intent posterior (in the manner of vision_msgs/ObjectHypothesis).
string object_name             # a SceneObject.name
float64 probability            # P(target = object_name | evidence so far), in [0, 1]
