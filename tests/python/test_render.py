"""explora.render(): real Cairo and OSMesa pictures of a recorded trial as RGBA arrays."""
import numpy as np
import pytest

import explora
from conftest import sql


@pytest.mark.parametrize("view", ["2d", "3d"])
def test_render_returns_a_picture_that_is_not_blank(campaign_db, view):
    trial_id = sql(campaign_db, "SELECT trial_id FROM trials ORDER BY trial_id LIMIT 1")[0][0]
    img = explora.render(campaign_db, trial_id, view=view, width=320, height=200)
    assert isinstance(img, np.ndarray) and img.shape == (200, 320, 4) and img.dtype == np.uint8
    colours, counts = np.unique(img.reshape(-1, 4), axis=0, return_counts=True)
    # walls, free space, robots, paths (2D, antialiased) or flat-shaded faces (3D): not one colour
    assert len(colours) > (20 if view == "2d" else 8)
    assert counts.max() < 0.9 * counts.sum()
    if view == "3d":
        assert [221, 230, 238, 255] in colours.tolist()  # kGlSkyColour: the GL context really drew
    assert img[..., 3].min() == 255  # opaque
    png = img._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 1000


def test_render_of_another_step_differs_and_bad_views_are_refused(campaign_db):
    trial_id = sql(campaign_db, "SELECT trial_id FROM trials ORDER BY trial_id LIMIT 1")[0][0]
    first = explora.render(campaign_db, trial_id, step=1, width=160, height=120)
    last = explora.render(campaign_db, trial_id, width=160, height=120)
    assert (first != last).any()
    with pytest.raises(explora.InputError):
        explora.render(campaign_db, trial_id, view="4d")
