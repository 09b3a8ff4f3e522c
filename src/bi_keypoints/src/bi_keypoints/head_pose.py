"""Head pose from the six 2-D face points with cv2.solvePnP against a generic 3-D face model.

The head frame follows REP-155's `face_<id>`: origin at the sellion (the deepest point of the
nose bridge, between the eyes), x forward out of the face, y to the person's left, z up.

FACE_MODEL_M gives the six points in that frame, in metres, for an average adult face. The
figures are rounded anthropometric means (Farkas-style measurements), not a scan of anyone:
  - outer eye corners (exocanthion): 90 mm apart, 5 mm below and 20 mm behind the sellion;
  - nose tip (pronasale): 48 mm below the sellion and 20 mm in front of it;
  - mouth corners (cheilion): 50 mm apart, 78 mm below the sellion, 8 mm behind it;
  - chin (menton / gnathion): 120 mm below the sellion (morphological face height), 5 mm behind.
Orientation from PnP depends on the model's shape only weakly; the translation scales with the
model's size, so a face 10 % larger than the mean reads 10 % farther away. `scale_to_depth`
fixes that with a measured depth.
"""
import numpy as np

from bi_geometry import matrix_to_quaternion_xyzw

FACE_MODEL_M = {
    "nose": (0.020, 0.0, -0.048),
    "chin": (-0.005, 0.0, -0.120),
    "left_eye": (-0.020, 0.045, -0.005),
    "right_eye": (-0.020, -0.045, -0.005),
    "left_mouth": (-0.008, 0.025, -0.078),
    "right_mouth": (-0.008, -0.025, -0.078),
}
FACE_POINT_ORDER = ("nose", "chin", "left_eye", "right_eye", "left_mouth", "right_mouth")

# Head frame axes seen from the camera when the person looks straight into it:
# x_face = -z_optical, y_face (person's left = image right) = +x_optical, z_face (up) = -y_optical.
FRONTAL_R = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])


class HeadPose:
    """Pose of the head frame in the camera optical frame: p_cam = R @ p_head + t."""

    def __init__(self, R, t, reprojection_error_px):
        self.R = np.asarray(R, float)
        self.t = np.asarray(t, float).reshape(3)
        self.reprojection_error_px = float(reprojection_error_px)

    @property
    def quaternion_xyzw(self):
        """(x, y, z, w) as a tuple of floats, w >= 0."""
        return tuple(float(v) for v in matrix_to_quaternion_xyzw(self.R))

    def facing(self):
        """Unit vector out of the face (head x axis) in the optical frame."""
        return self.R[:, 0].copy()

    def transform(self, p_head):
        return self.R @ np.asarray(p_head, float) + self.t


def estimate_head_pose(face_pixels, intrinsics, model=FACE_MODEL_M):
    """face_pixels {name: (u, v)} for the six FACE_POINT_ORDER names -> HeadPose or None.

    Uses cv2.SOLVEPNP_SQPNP (globally optimal for n >= 3, no initial guess needed), then a
    Levenberg-Marquardt refinement. Distortion from the intrinsics is honoured. Returns None when a
    point is missing or the solution puts the face behind the camera.
    """
    import cv2

    if face_pixels is None or any(n not in face_pixels for n in FACE_POINT_ORDER):
        return None
    obj = np.array([model[n] for n in FACE_POINT_ORDER], dtype=np.float64)
    img = np.array([face_pixels[n] for n in FACE_POINT_ORDER], dtype=np.float64)
    if not np.all(np.isfinite(img)):
        return None
    K = intrinsics.matrix()
    dist = intrinsics.distortion if intrinsics.has_distortion() else np.zeros(5)
    ok, rvec, tvec = cv2.solvePnP(obj, img, K, dist, flags=cv2.SOLVEPNP_SQPNP)
    if not ok:
        return None
    rvec, tvec = cv2.solvePnPRefineLM(obj, img, K, dist, rvec, tvec)
    R, _ = cv2.Rodrigues(rvec)
    if (R @ obj.T + tvec)[2].min() <= 0:  # a face point behind the camera
        return None
    proj, _ = cv2.projectPoints(obj, rvec, tvec, K, dist)
    err = float(np.sqrt(np.mean(np.sum((proj.reshape(-1, 2) - img) ** 2, axis=1))))
    return HeadPose(R, tvec, err)


def scale_to_depth(pose, name, measured_z, model=FACE_MODEL_M):
    """Rescale the pose's translation so that the model point `name` lies at the measured depth
    `measured_z` (metres, optical z). Scaling t about the camera centre keeps the image of the
    head frame's origin fixed; the rotation is unchanged. Returns a new HeadPose."""
    if measured_z is None or not np.isfinite(measured_z) or measured_z <= 0:
        return pose
    z_model = pose.transform(model[name])[2]
    if z_model <= 0:
        return pose
    # Solve for s: (R m + s t)_z = measured_z
    rz = (pose.R @ np.asarray(model[name], float))[2]
    s = (measured_z - rz) / pose.t[2]
    if s <= 0:
        return pose
    return HeadPose(pose.R, pose.t * s, pose.reprojection_error_px)
