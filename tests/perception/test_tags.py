"""TagDetector: the whole-image search and the closer search in a region."""

import cv2
import numpy as np

from flexbt.perception.tags import TagDetector


def _image_with_tag(tag: int, at: tuple[int, int], side: int = 80) -> np.ndarray:
    marker = cv2.aruco.generateImageMarker(
        cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11), tag, side)
    image = np.full((480, 640), 255, dtype=np.uint8)
    x, y = at
    image[y:y + side, x:x + side] = marker
    return image


def test_a_region_search_gives_corners_in_the_whole_image():
    image = _image_with_tag(7, (300, 120))
    found = TagDetector().detect_in(image, (290, 110, 100, 100))
    assert [t.tag for t in found] == [7]
    assert np.allclose(found[0].center, (300 + 40, 120 + 40), atol=1.5)


def test_a_region_without_the_tag_finds_nothing():
    image = _image_with_tag(7, (300, 120))
    assert TagDetector().detect_in(image, (20, 300, 100, 100)) == []


def test_the_whole_image_search_and_the_region_search_agree():
    image = _image_with_tag(3, (100, 200))
    whole = TagDetector().detect(image)
    near = TagDetector().detect_in(image, (90, 190, 100, 100))
    assert [t.tag for t in whole] == [t.tag for t in near] == [3]
    assert np.allclose(whole[0].center, near[0].center, atol=1.0)
