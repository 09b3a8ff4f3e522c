# The face and working-hand keypoints of one person at one camera frame (paper Fig. 2).
# header.stamp is the image's capture time; header.frame_id the frame of every point
# (normally the camera's optical frame, e.g. camera_color_optical_frame).
Header header
string person_id               # free-form id of the person ("" when there is only one)
string hand                    # which hand the hand points belong to: HAND_RIGHT or HAND_LEFT
Keypoint[] points              # any subset of the names below, in any order

string HAND_RIGHT=right
string HAND_LEFT=left

# Face points (head orientation, paper III-A.1)
string NOSE=nose
string CHIN=chin
# outer corner of the left eye
string LEFT_EYE=left_eye
# outer corner of the right eye
string RIGHT_EYE=right_eye
# left mouth corner
string LEFT_MOUTH=left_mouth
# right mouth corner
string RIGHT_MOUTH=right_mouth
# Hand points (palm orientation and velocity, paper III-A.2-3)
string WRIST=wrist
string INDEX_MCP=index_mcp
string PINKY_MCP=pinky_mcp
