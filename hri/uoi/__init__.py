"""Users of interest (Section 3.4, Algorithm 2): who faces the camera and speaks."""

from hri.uoi.facing import CLASSIFIERS, FacingClassifier, make_classifier, sequence_features
from hri.uoi.features import LIP_LANDMARKS, lip_distance, lip_opening, mesh_radius, normalize_landmarks
from hri.uoi.speaking import SHIPPED_SPEAKING, SPEAKING_RULES, LipMotionDetector, SpeakingDetector, make_speaking_detector
from hri.uoi.users import UserOfInterest, UserState
from hri.uoi.weights import recency_weights

__all__ = [
    "CLASSIFIERS", "LIP_LANDMARKS", "SHIPPED_SPEAKING", "SPEAKING_RULES", "FacingClassifier", "LipMotionDetector", "SpeakingDetector", "UserOfInterest", "UserState",
    "lip_distance", "lip_opening", "make_classifier", "make_speaking_detector", "mesh_radius", "normalize_landmarks", "recency_weights", "sequence_features",
]
