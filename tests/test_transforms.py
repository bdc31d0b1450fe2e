"""The one rigid-transform check, and that the PUMA's kinematics and arm commands use it."""

import numpy as np
import pytest

from hand_drake.errors import InputError
from hand_drake.puma.kinematics import inverse_kinematics
from hand_drake.transforms import rigid_transform_matrix, rigid_transform_rows


def test_accepts_a_rigid_transform_as_an_array_or_rows():
    X = np.eye(4)
    X[:3, 3] = [0.1, 0.2, 0.3]
    assert rigid_transform_rows(X, "X")[0] == (1.0, 0.0, 0.0, 0.1)
    np.testing.assert_array_equal(rigid_transform_matrix(X.tolist(), "X"), X)


@pytest.mark.parametrize("X, message", [
    ("pose", "X must be a 4×4 rigid transform"), (np.eye(3), "X must be a finite 4×4 rigid transform"),
    (np.diag([1.0, 1.0, 2.0, 1.0]), "X must be a rigid transform"),
    (np.diag([1.0, 1.0, -1.0, 1.0]), "X must be a rigid transform"),
])
def test_rejects_what_is_not_a_finite_rigid_transform(X, message):
    with pytest.raises(InputError, match=message):
        rigid_transform_matrix(X, "X")


def test_inverse_kinematics_checks_its_pose_with_it():
    with pytest.raises(InputError, match="X_AE must be a rigid transform"):
        inverse_kinematics(np.diag([1.0, 1.0, 2.0, 1.0]))
