# The robot's task sequence S = (s_1 .. s_k) and what happened to each subtask (paper III-C).
# A subtask is named by the object it moves to the drop location ("milk", "banana", ...).
Header header                  # stamp: when the state changed; frame_id: unused (no geometry), ""
string[] sequence              # the full sequence as configured, in order
string[] pending               # still to be done by the robot, in execution order
string[] done                  # completed by the robot
string[] taken_by_person       # removed because the person is going for / took its object
string current                 # the subtask the robot is executing now, "" when idle or finished
bool finished                  # true when no subtask is pending or current
string[] contested             # current/pending subtasks the person's reach may still be for
                               # (P >= ~contest_threshold within the last ~contest_frames
                               # posteriors): an executor should not start grasping them yet
string event                   # what changed, human readable, e.g. "person predicted on banana"
