"""REP-155 (ROS4HRI) TF frames -> the keypoints the intent filter reads, without ROS.

The adapter turns the frames into a PersonKeypoints-equivalent point set (so the intent node,
its tf2 step, gates and markers are the same for both inputs):

- head: the six face points of the library's face model (bi_intent.features.FACE_MODEL) placed
  rigidly in `gaze_<faceID>` (optical convention: z along the gaze, x right, y down) or in
  `face_<faceID>` (x forward out of the face, y left, z up). The model's sellion (midpoint of
  the outer eye corners) sits at the frame origin, as REP-155 puts the face frame's origin at the
  sellion; the head-pose step then recovers exactly the frame's gaze axis.
- hand velocity: the origin of `r_wrist_<bodyID>` / `l_wrist_<bodyID>` is the wrist point; the
  filter differentiates it over the message stamps.
- hand orientation: REP-155 has no hand frame (the wrist link is fixed to the forearm), so the
  palm points are left unobserved and that modality is marginalised, unless a hand frame is
  given: its +z is the back-of-hand normal (palm down = +z up, the library's convention), +x
  points from the wrist to the fingers. index/pinky MCP are then placed so that the library's
  cross product gives exactly that +z.
"""
import numpy as np

from bi_intent.features import FACE_MODEL

# model coordinates (x toward the person's left, y up, z forward) -> frame coordinates
GAZE_FROM_MODEL = np.diag([-1.0, -1.0, 1.0])          # gaze_: x right, y down, z forward
FACE_FROM_MODEL = np.array([[0.0, 0.0, 1.0],            # face_: x forward,
                            [1.0, 0.0, 0.0],            #        y left,
                            [0.0, 1.0, 0.0]])           #        z up
SELLION = (np.asarray(FACE_MODEL["left_eye"], float) + np.asarray(FACE_MODEL["right_eye"], float)) / 2
MCP_REACH = 0.08      # m, wrist to the knuckles along the hand frame's x
MCP_HALF_SPAN = 0.04  # m, half the index-pinky knuckle distance


def face_points(ref_T_frame, frame_kind="gaze"):
    """{face point name: xyz in the reference frame} from the pose (4x4) of gaze_/face_<id>."""
    M = GAZE_FROM_MODEL if frame_kind == "gaze" else FACE_FROM_MODEL
    R, t = ref_T_frame[:3, :3], ref_T_frame[:3, 3]
    return {name: R @ (M @ (np.asarray(p, float) - SELLION)) + t for name, p in FACE_MODEL.items()}


def hand_points(ref_T_wrist, ref_T_hand=None, hand="right"):
    """{wrist, index_mcp, pinky_mcp: xyz or None}; without a hand frame only the wrist."""
    out = {"wrist": np.asarray(ref_T_wrist[:3, 3], float), "index_mcp": None, "pinky_mcp": None}
    if ref_T_hand is not None:
        x, y = ref_T_hand[:3, 0], ref_T_hand[:3, 1]
        w = out["wrist"]
        side = 1.0 if hand == "right" else -1.0   # (pinky-w) x (index-w) = 2*L*d*side*z
        out["index_mcp"] = w + MCP_REACH * x + side * MCP_HALF_SPAN * y
        out["pinky_mcp"] = w + MCP_REACH * x - side * MCP_HALF_SPAN * y
    return out


def frame_names(face_id, body_id, hand="right", use_face_frame=False):
    """(head frame or "", wrist frame or "") of REP-155 for the given ids."""
    head = (("face_" if use_face_frame else "gaze_") + face_id) if face_id else ""
    wrist = (("r_wrist_" if hand == "right" else "l_wrist_") + body_id) if body_id else ""
    return head, wrist
