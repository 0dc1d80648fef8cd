"""The one interface every 2-D object detector back end implements, and how one is chosen by name.

Perception stages after the detector (per-object clouds, poses, counting, describing) code
against :class:`Detector` only, so a team can swap homebot's shipped CPU model (``default``) for
its own YOLO export (``yolo``) or, in tests of later stages, the renderer's segmentation
(a named back end that ``sim`` registers; nothing under ``skills/`` reads the simulator) without
changing a line. Back ends are plug-ins in the entry-point group ``homebot.detectors``
(pyproject.toml), like skills and robots, so a third party adds one without editing homebot.

A back end is any class or factory registered there that, called with keyword options, returns
an object with a ``name`` and a ``detect(image) -> list[Detection]`` method; boxes are pixels
of ``image.rgb``, labels are object-library names (``sim/worlds/objects/library.yaml``).
"""

from __future__ import annotations

from importlib.metadata import entry_points
from typing import Any, Protocol, runtime_checkable

from engine.errors import HomebotError, NotAvailable
from robots.hal import RGBDImage
from skills.perception.models import Detection

GROUP = "homebot.detectors"

__all__ = ["GROUP", "Detector", "detector_names", "load_detector"]


@runtime_checkable
class Detector(Protocol):
    """A 2-D detector: one RGB-D capture in, scored boxes of known objects out.

    ``detect`` must not move the robot or keep state that changes its answer for the same image
    (trackers live in later stages). ``Detection.detector`` carries ``name`` so a trace tells
    which back end saw what.
    """

    name: str

    def detect(self, image: RGBDImage) -> list[Detection]:
        """Detections in ``image`` (pixel boxes of ``image.rgb``), best score first."""
        ...


def detector_names() -> list[str]:
    """The registered detector back ends, sorted (``default``, ``yolo`` and the plug-ins installed)."""
    return sorted({ep.name for ep in entry_points(group=GROUP)})


def load_detector(name: str = "default", *, where: str | None = None, robot: Any = None, **options: Any) -> Detector:
    """The detector registered as ``name``, built with ``options`` (e.g. ``model=``, ``score_threshold=``).

    Args:
        name: entry-point alias in ``homebot.detectors``.
        where: where the name came from (``mission.yaml:12:9``, ``--detector``), put in front of
            the error so the user sees which line to fix.
        robot: the robot whose captures the detector will see; handed to a back end whose factory
            has a ``robot`` parameter (a back end that keys its state by robot), so a skill loads
            every back end the same way without knowing what one needs.
        options: keyword options passed to the back end's factory.

    Raises:
        NotAvailable: unknown name (with did-you-mean and the known names), or a back end whose
            dependency or model file is missing.
    """
    from engine.registry import unknown_name_hint

    prefix = f"{where}: " if where else ""
    eps = {ep.name: ep for ep in entry_points(group=GROUP)}
    if name not in eps:
        raise NotAvailable(
            f"{prefix}unknown detector {name!r}",
            hint=unknown_name_hint(name, set(eps), "detectors"),
            reference="unknown-detector",
        )
    try:
        factory = eps[name].load()
    except ImportError as exc:
        raise NotAvailable(
            f"{prefix}detector {name!r} could not be loaded: {exc}",
            hint="reinstall homebot with `pip install -e .` or install the missing package",
        ) from exc
    if robot is not None and _takes_robot(factory):
        options = {**options, "robot": robot}
    try:
        detector = factory(**options)
    except TypeError as exc:
        raise HomebotError(
            f"{prefix}detector {name!r} does not take these options ({', '.join(sorted(options)) or 'none'}): {exc}",
            hint="see the back end's docstring for its options",
            reference="bad-detector-options",
        ) from exc
    if not isinstance(detector, Detector):
        raise HomebotError(
            f"{prefix}detector plug-in {name!r} ({eps[name].value}) does not implement name and detect(image)",
            hint="a homebot.detectors entry point must return an object with `name` and `detect(image)`",
        )
    return detector


def _takes_robot(factory: Any) -> bool:
    """Whether a back end's factory names a ``robot`` parameter (``**options`` alone does not count:
    a back end that passes its options on to a model would choke on a robot)."""
    import inspect

    try:
        return "robot" in inspect.signature(factory).parameters
    except (TypeError, ValueError):
        return False
