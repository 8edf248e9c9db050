"""ONNX export of a clone: one self-contained file, normalisation in the graph, dynamic batch.

The graph maps ``input`` (B, n_inputs) in raw units (time [s], or phase, then q [rad] and qd
[rad/s] for the state variant) to ``output`` (B, J + 1): joint angles [rad] and the ended flag,
exactly as ``CloneNet.forward``. The clone's config is stored as JSON in the model's metadata
(``k2p_clone_config``) so a runtime knows the robot type, joint order and duration.
"""

from __future__ import annotations

import contextlib
import json
import logging
import warnings
from pathlib import Path

import torch

from k2p.motion.errors import FormatError, exception_reason
from k2p.motion.fileio import atomic_path

from .network import CloneConfig, CloneNet

INPUT_NAME = "input"
OUTPUT_NAME = "output"
CONFIG_KEY = "k2p_clone_config"
META_KEY = "k2p_clone_meta"


@contextlib.contextmanager
def _quiet_exporter():
    """The exporter logs warnings about optional packages (torchvision) and deprecations."""
    logger = logging.getLogger("torch.onnx")
    level = logger.level
    logger.setLevel(logging.ERROR)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        logger.setLevel(level)


def export_onnx(net: CloneNet, path: str | Path, meta: dict | None = None, opset: int = 18) -> None:
    """Write ``net`` to ``path`` as one ONNX file (weights inside, batch axis dynamic)."""
    doc = (
        f"k2p clone, robot type {net.config.robot_type}: {INPUT_NAME} (batch, {net.config.n_inputs}) "
        f"[{_input_doc(net.config)}] -> {OUTPUT_NAME} (batch, {net.config.n_outputs}) "
        f"[joint angles rad in order {' '.join(net.config.joint_names)}, then the ended flag]"
    )
    metadata = {CONFIG_KEY: net.config.to_json(), META_KEY: json.dumps(meta or {}, sort_keys=True)}
    export_module_onnx(net, net.config.n_inputs, path, doc, metadata, opset)


def export_module_onnx(
    module: torch.nn.Module, n_inputs: int, path: str | Path, doc: str, metadata: dict[str, str], opset: int = 18
) -> None:
    """Write a (B, n_inputs) -> (B, n) torch module to ``path`` as one checked ONNX file with a
    dynamic batch axis, ``doc`` as its doc string and ``metadata`` as its metadata properties."""
    import onnx

    module = module.eval()
    example = torch.zeros(2, n_inputs)
    with atomic_path(path) as tmp, _quiet_exporter():
        program = torch.onnx.export(
            module,
            (example,),
            dynamo=True,
            input_names=[INPUT_NAME],
            output_names=[OUTPUT_NAME],
            dynamic_shapes={"x" if isinstance(module, CloneNet) else "obs": {0: torch.export.Dim("batch")}},
            opset_version=opset,
            external_data=False,
            verbose=False,
        )
        model = program.model_proto
        model.doc_string = doc
        for key, value in metadata.items():
            _set_meta(model, key, value)
        onnx.checker.check_model(model)
        onnx.save_model(model, str(tmp), save_as_external_data=False)


def _input_doc(config: CloneConfig) -> str:
    if config.input == "phase":
        return "phase in [0, 1]"
    if config.input == "time":
        return f"time s in [0, {config.duration_s:.3f}]"
    return "time s, q rad (J), qd rad/s (J)"


def _set_meta(model, key: str, value: str) -> None:
    for prop in model.metadata_props:
        if prop.key == key:
            prop.value = value
            return
    entry = model.metadata_props.add()
    entry.key, entry.value = key, value


def onnx_config(path: str | Path) -> CloneConfig:
    """The clone config stored in an exported ONNX file."""
    import onnx

    try:
        model = onnx.load_model(str(path), load_external_data=False)
    except Exception as exc:
        raise FormatError(
            path, None, f"not a readable ONNX file ({exception_reason(exc)})", "an ONNX file from `k2p export`"
        ) from None
    props = {p.key: p.value for p in model.metadata_props}
    if CONFIG_KEY not in props:
        raise FormatError(path, None, f"no {CONFIG_KEY} metadata", "an ONNX file from `k2p export`")
    try:
        return CloneConfig.from_json(props[CONFIG_KEY])
    except Exception as exc:
        raise FormatError(path, None, f"bad {CONFIG_KEY} metadata ({exc})") from None


def describe_onnx(path: str | Path) -> dict:
    """JSON-able summary of an exported ONNX file for ``k2p info``."""
    from .checkpoint import config_summary

    config = onnx_config(path)
    return {
        "file": str(path),
        "kind": "onnx",
        "architecture": config_summary(config),
        "robot_type": config.robot_type,
        "input": config.input,
        "duration_s": config.duration_s,
        "source": config.source,
        "bytes": Path(path).stat().st_size,
    }
