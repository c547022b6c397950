"""Checkpoints and policies as plain data: arrays in an .npz, everything else as JSON.

A run directory may come from someone else, so reading it must never run code: no pickle.
One `.npz` file holds every array (read with `allow_pickle=False`) and, as a byte array named
`tree.json`, the payload's structure with its scalars (counters, RNG states, history).  Arrays
appear in the JSON as {"array": i}.  Named tuples (optax states) are stored as tuples; a loader
that needs the exact Python structure back passes a template (`restructure`).

Writes are atomic (`atomic_file.save_npz`): a kill at any moment leaves either the previous
checkpoint or the new one, never half of one.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path
from typing import Any

import jax
import numpy as np

from symrl import atomic_file
from symrl.errors import DataError

TREE_ENTRY = "tree.json"
FORMAT = "symrl-checkpoint-1"


def save(path: Path, payload: dict[str, Any]) -> None:
    arrays: dict[str, np.ndarray] = {}
    tree = {"format": FORMAT, "payload": _encode(payload, arrays)}
    arrays[TREE_ENTRY] = np.frombuffer(json.dumps(tree).encode(), dtype=np.uint8)
    atomic_file.save_npz(path, arrays)


def load(path: Path) -> dict[str, Any]:
    """The payload `save` wrote; any other file is a one-line DataError, and nothing runs."""
    try:
        with np.load(path, allow_pickle=False) as data:
            tree = json.loads(bytes(data[TREE_ENTRY]).decode())
            if not isinstance(tree, dict) or tree.get("format") != FORMAT:
                raise DataError(f"{path}: not a symrl checkpoint (format {FORMAT} expected)")
            payload = _decode(tree.get("payload"), data)
    except DataError:
        raise
    except (OSError, EOFError, KeyError, ValueError, TypeError, zipfile.BadZipFile,
            RecursionError, UnicodeDecodeError) as exc:
        raise DataError(f"{path}: unreadable checkpoint ({type(exc).__name__}: "
                        f"{str(exc).splitlines()[0] if str(exc) else 'malformed'})") from None
    if not isinstance(payload, dict):
        raise DataError(f"{path}: not a symrl checkpoint (its payload is not a mapping)")
    return payload


def agent_state(payload: dict[str, Any], agent: Any, where: str) -> Any:
    """The payload's agent state in the structure `agent` builds (its fresh state is the
    template), for a checkpoint or a policy alike."""
    if "agent_state" not in payload:
        raise DataError(f"{where}: not a symrl checkpoint or policy (no agent_state)")
    return restructure(payload["agent_state"], agent.init(jax.random.PRNGKey(0)), where)


def restructure(stored: Any, template: Any, where: str) -> Any:
    """`stored`'s leaves in `template`'s pytree structure (named tuples and all), after checking
    that every leaf has the template's shape and dtype."""
    leaves = jax.tree_util.tree_leaves(stored)
    expected = jax.tree_util.tree_leaves(template)
    if len(leaves) != len(expected) or any(
            np.shape(a) != np.shape(b) or np.asarray(a).dtype != np.asarray(b).dtype
            for a, b in zip(leaves, expected)):
        raise DataError(f"{where}: its agent state does not match this agent (different networks "
                        "or sizes)")
    return jax.tree_util.tree_unflatten(jax.tree_util.tree_structure(template),
                                        [jax.numpy.asarray(x) for x in leaves])


def _encode(value: Any, arrays: dict[str, np.ndarray]) -> Any:
    if isinstance(value, (jax.Array, np.ndarray, np.generic)):
        key = f"a{len(arrays)}"
        arrays[key] = np.asarray(value)
        return {"scalar" if isinstance(value, np.generic) else "array": key}
    if value is None or isinstance(value, (bool, int, float, str)):
        return {"value": value}
    if isinstance(value, dict):
        if not all(isinstance(k, str) for k in value):
            raise TypeError(f"checkpoint: mapping keys must be strings, got {list(value)[:3]}")
        return {"dict": {k: _encode(v, arrays) for k, v in value.items()}}
    if isinstance(value, tuple):          # named tuples too: their fields in order
        return {"tuple": [_encode(v, arrays) for v in value]}
    if isinstance(value, list):
        return {"list": [_encode(v, arrays) for v in value]}
    raise TypeError(f"checkpoint: cannot store a {type(value).__name__}")


def _decode(node: Any, arrays: Any) -> Any:
    if not isinstance(node, dict) or len(node) != 1:
        raise ValueError("malformed tree entry")
    (kind, body), = node.items()
    if kind == "value":
        if body is not None and not isinstance(body, (bool, int, float, str)):
            raise ValueError("malformed value")
        return body
    if kind in ("array", "scalar"):
        if not isinstance(body, str) or body == TREE_ENTRY:
            raise ValueError("malformed array reference")
        array = arrays[body]
        return array[()] if kind == "scalar" else array
    if kind == "dict" and isinstance(body, dict):
        return {k: _decode(v, arrays) for k, v in body.items()}
    if kind in ("tuple", "list") and isinstance(body, list):
        items = [_decode(v, arrays) for v in body]
        return tuple(items) if kind == "tuple" else items
    raise ValueError(f"unknown tree entry {kind!r}")
