"""The configs shipped inside the package (``blistercli/configs``), readable from any
folder after ``pip install``."""
from importlib import resources
from pathlib import Path

from blistercli.errors import InputError


# shipped files beside the ensemble configs that are not ones
NOT_ENSEMBLE = {"phase-example"}


def shipped_configs():
    """{name: path} of the ensemble configs shipped with the package (default, ...)."""
    root = resources.files("blistercli") / "configs"
    return {p.name[:-5]: Path(str(p)) for p in root.iterdir()
            if p.name.endswith(".yaml") and p.name[:-5] not in NOT_ENSEMBLE}


def shipped(relative):
    """Path of a shipped file, e.g. ``paper/fig9.yaml`` or ``observations/paper-experiment.yaml``."""
    path = Path(str(resources.files("blistercli") / "configs" / relative))
    if not path.is_file():
        raise InputError("config", f"no shipped file {relative}", "reinstall blistercli")
    return path


def resolve_config_path(value, field="CONFIG"):
    """A config path as given, or the shipped config of that name ('default', 'rho-T.yaml')."""
    path = Path(value)
    if path.exists():
        return path
    name = path.name[:-5] if path.name.endswith(".yaml") else path.name
    configs = shipped_configs()
    if str(path.parent) in (".", "configs") and name in configs:
        return configs[name]
    raise InputError(field, f"{value} does not exist",
                     f"give a YAML file, or one of the shipped configs: {', '.join(sorted(configs))}")
