"""Shared by the notched-beam checks (parameters/beam.geo, gamma = 0.5): its
geometry and the test that a crack starts at the notch tip."""
from common import check

NOTCH_TIP = (0.0635, 0.01905)  # centre of the tip face (m)
NOTCH_WIDTH = 0.5e-3  # the prm files' notch_width (m)
LOAD_POINT = (0.1143, 0.0762)  # mid-span, top face (m)


def check_starts_at_notch_tip(summary, h):
    """crack_initiation_position, the centroid of the facets found at the
    first check, lies within 3 h of the tip face. The first cells to
    over-stretch touch the face, and cells there have edges up to 2 h for a
    mesh of size h (measured: 1.9 h at 2.5 mm, 2.0 h at 1.15 mm); 3 h leaves
    room for a few such cells in the first check, and the other places a
    crack could start (the supports, the load patch) are 50 mm or more away."""
    x, y, _ = summary["crack_initiation_position"]
    check(abs(x - NOTCH_TIP[0]) <= NOTCH_WIDTH / 2 + 3 * h and abs(y - NOTCH_TIP[1]) <= 3 * h,
          f"it starts at the notch tip: ({x * 1e3:.2f}, {y * 1e3:.2f}) mm, within 3 h = "
          f"{3 * h * 1e3:.2f} mm of the tip face at (63.5, 19.05) mm")
