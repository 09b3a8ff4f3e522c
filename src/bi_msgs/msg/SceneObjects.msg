# The current set of candidate targets. header.frame_id is normally the robot base frame.
Header header
SceneObject[] objects
