"""The swimmer's shape from the body geometry the model declares (the plugin's body, recorded in
the manifest as model.body; docs/plugin-guide.md): no knowledge of any model here."""
import numpy as np

from .._files import DataError


class Body:
    """The links, head first: lengths, and each link's absolute angle pose * theta + sum of
    coefficient * state; the pose (x, y) is the centre of the reference link."""

    def __init__(self, description, state_names):
        links = description["links"]
        self.lengths = np.array([float(link["length"]) for link in links])
        self.pose = np.array([float(link.get("pose", 1.0)) for link in links])
        # Angle coefficients as a (links x states) matrix over the given state columns.
        self.coefficients = np.zeros((len(links), len(state_names)))
        for i, link in enumerate(links):
            for name, coefficient in (link.get("angle") or {}).items():
                if name not in state_names:
                    raise DataError("manifest.json", None, "model.body.links[%d].angle names the state '%s', "
                                    "which the trajectory lacks" % (i, name))
                self.coefficients[i, list(state_names).index(name)] += float(coefficient)
        self.reference = int(description.get("reference_link", 0))
        if not 0 <= self.reference < len(links):
            raise DataError("manifest.json", None, "model.body.reference_link %d is not a link (0 to %d)"
                            % (self.reference, len(links) - 1))

    def total_length(self):
        return float(self.lengths.sum())


def body_of(description, state_names):
    """The Body of a model description (a dict as model.body), or None: then no sketches."""
    if not isinstance(description, dict) or not description.get("links"):
        return None
    return Body(description, list(state_names))


def swimmer_points(z, x, y, theta, body):
    """Joint and tip positions, head tip first: link i at its absolute angle, axis pointing
    towards the head, joined end to end, the reference link's centre at the pose (x, y)."""
    n, r, length = len(body.lengths), body.reference, body.lengths
    angle = body.pose * theta + body.coefficients @ np.asarray(z, dtype=float)
    axis = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    centre = np.zeros((n, 2))
    centre[r] = (x, y)
    for i in range(r + 1, n):
        centre[i] = centre[i - 1] - 0.5 * (length[i - 1] * axis[i - 1] + length[i] * axis[i])
    for i in range(r - 1, -1, -1):
        centre[i] = centre[i + 1] + 0.5 * (length[i + 1] * axis[i + 1] + length[i] * axis[i])
    head_tip = centre[0] + 0.5 * length[0] * axis[0]
    rest = centre - 0.5 * length[:, None] * axis  # tail end of link i = joint i (and the tail tip last)
    return np.vstack([head_tip, rest])


def draw_swimmer(ax, points, colour, linewidth=2.0, alpha=1.0, zorder=3, joints=True):
    ax.plot(points[:, 0], points[:, 1], "-", color=colour, lw=linewidth, alpha=alpha,
            solid_capstyle="round", zorder=zorder)
    if joints and len(points) > 2:
        ax.plot(points[1:-1, 0], points[1:-1, 1], "o", color=colour, ms=linewidth * 1.3, alpha=alpha,
                zorder=zorder + 0.1)
    # The head: a filled dot at the free end of link 1.
    ax.plot(points[0, 0], points[0, 1], "o", color=colour, ms=linewidth * 2.2, alpha=alpha, zorder=zorder + 0.2,
            markeredgecolor="white", markeredgewidth=0.5)


def sketch_shapes_along(ax, orbit, swimmer, count=8):
    """Small swimmer shapes (body frame, body link horizontal) beside points of the orbit."""
    span = max(np.ptp(orbit[:, 0]), np.ptp(orbit[:, 1]), 1e-9)
    scale = 0.06 * span  # sketch size: a fraction of the orbit's extent
    centre = orbit.mean(axis=0)[:2]
    picks = np.linspace(0, len(orbit) - 1, count, endpoint=False).round().astype(int)
    for i in picks:
        p = orbit[i, :2]
        outward = p - centre
        norm = np.hypot(*outward)
        offset = outward / norm * 0.1 * span if norm > 0 else np.zeros(2)
        shape = swimmer_points(orbit[i], 0.0, 0.0, 0.0, swimmer) * scale
        shape -= shape.mean(axis=0)
        where = p + offset
        ax.plot([p[0], where[0]], [p[1], where[1]], ":", color="0.5", lw=0.7, zorder=2)
        ax.plot(p[0], p[1], ".", color="0.15", ms=4, zorder=4)
        draw_swimmer(ax, shape + where, "0.15", linewidth=1.6, zorder=5)
    ax.margins(0.12)
