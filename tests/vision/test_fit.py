"""How well a region fills its enclosing circle (vision/fit.py), worked out for a square and a disc."""

import math

import cv2
import numpy as np
import pytest

from arena.vision.fit import circle_fill, fill_ratios


def outline(mask: np.ndarray) -> np.ndarray:
    return cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)[0][0]


def test_a_square_fills_two_over_pi_of_its_enclosing_circle():
    # pixel centres 0..19: the hull is a 19 x 19 square, its enclosing circle of radius 19 / sqrt(2)
    mask = np.zeros((30, 30), np.uint8)
    mask[5:25, 5:25] = 1
    square = outline(mask)
    assert circle_fill(square) == pytest.approx(2 / math.pi, rel=1e-3)
    assert circle_fill(square) == fill_ratios(square)[1]


def test_a_disc_nearly_fills_it_and_a_point_not_at_all():
    mask = np.zeros((61, 61), np.uint8)
    cv2.circle(mask, (30, 30), 25, 1, -1)
    assert circle_fill(outline(mask)) == pytest.approx(1.0, abs=0.03)  # the hull of lattice points, a little less
    assert circle_fill(np.array([[[3, 4]]], np.int32)) == 0.0 == fill_ratios(np.array([[[3, 4]]], np.int32))[1]
