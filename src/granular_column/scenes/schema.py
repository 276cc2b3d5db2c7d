"""The workflow config's JSON schema (workflow/schemas/config.schema.yaml), checked without
Snakemake: :func:`check_schema` raises a one-line :class:`~granular_column.errors.ConfigError`
naming the key path, the value and what the schema allows, where Snakemake's ``validate``
prints jsonschema's dump of the schema fragment. The full jsonschema report goes to a log file
when one is given.

As Snakemake's ``validate(config, schema)`` it fills in the schema's defaults (a copy of each,
only inside blocks that are mappings). Beyond the schema it refuses NaN anywhere (JSON Schema
compares NaN with no bound, so ``minimum`` lets it through) and infinities except in the
alphas of the linear scenes (``alpha: .inf`` is the exact k_n = n chain, models.column).
jsonschema and PyYAML are imported when the check runs.
"""

import copy
import math
from pathlib import Path

from granular_column.errors import ConfigError

# where an infinite number is allowed: (block, key) of the linear scenes' alphas
INFINITE_ALLOWED = {
    ("profiles", "alpha"),
    ("decay", "alpha"),
    ("collapse", "alpha"),
    ("decay", "figure_alpha"),
}
VALUE_CHARS = 80  # a value longer than this, as text, is cut in the message


def key_path(path) -> str:
    """``config['a']['b'][0]`` for the path ('a', 'b', 0)."""
    return "config" + "".join(f"[{part!r}]" for part in path)


def _shown(value) -> str:
    text = repr(value)
    return text if len(text) <= VALUE_CHARS else text[: VALUE_CHARS - 5] + " ...]"


BOUNDS = (
    ("minimum", ">="),
    ("exclusiveMinimum", ">"),
    ("maximum", "<="),
    ("exclusiveMaximum", "<"),
)


def _rule(error) -> str:
    """What the schema asks of the value, in words."""
    schema, kind = error.schema, error.validator
    if kind in dict(BOUNDS):
        bounds = " and ".join(f"{sign} {schema[key]:g}" for key, sign in BOUNDS if key in schema)
        types = schema.get("type", "number")
        noun = "an integer" if types == "integer" else "a number"
        return f"must be {noun} {bounds}"
    if kind == "type":
        wanted = error.validator_value
        wanted = " or ".join(wanted) if isinstance(wanted, list) else wanted
        return f"must be of type {wanted}"
    if kind == "enum":
        return f"must be one of {error.validator_value}"
    if kind == "minItems":
        return f"must have at least {error.validator_value} entries"
    if kind == "maxItems":
        return f"must have at most {error.validator_value} entries"
    if kind == "uniqueItems":
        return "must not list an entry twice"
    if kind == "minLength":
        return f"must have at least {error.validator_value} characters"
    if kind == "minProperties":
        return f"must have at least {error.validator_value} entries"
    if kind == "pattern":
        return f"must match the pattern {error.validator_value!r}"
    if kind == "oneOf" and all(set(s) == {"required"} for s in error.validator_value):
        names = [s["required"][0] for s in error.validator_value]
        return f"must have exactly one of the keys {names}"
    return error.message.replace("\n", " ")


def message(error) -> str:
    """One line for one jsonschema ValidationError: the key path, the value, the rule."""
    path = list(error.absolute_path)
    about = error.schema.get("description")
    about = f" ({' '.join(about.split())})" if isinstance(about, str) else ""
    if error.validator == "required":
        missing = [key for key in error.validator_value if key not in error.instance]
        return f"{key_path(path)}: the key {missing[0]!r} is missing (required: {error.validator_value})"
    if error.validator == "additionalProperties" and error.validator_value is False:
        known = set(error.schema.get("properties", {}))
        unknown = sorted(map(str, set(error.instance) - known))
        return f"{key_path(path)}: unknown key {unknown[0]!r} (allowed: {sorted(known)})"
    if "propertyNames" in error.relative_schema_path:
        return f"{key_path([*path, error.instance])}: the name {error.instance!r} {_rule(error)}"
    return f"{key_path(path)}={_shown(error.instance)}: {_rule(error)}{about}"


def _validator(schema):
    """The schema's validator class, extended to set defaults as Snakemake's validate does."""
    from jsonschema import validators

    base = validators.validator_for(schema)
    properties = base.VALIDATORS["properties"]

    def set_defaults(validator, subschemas, instance, schema):
        if isinstance(instance, dict):
            for key, subschema in subschemas.items():
                if isinstance(subschema, dict) and "default" in subschema:
                    instance.setdefault(key, copy.deepcopy(subschema["default"]))
        yield from properties(validator, subschemas, instance, schema)

    return validators.extend(base, {"properties": set_defaults})


def load_schema(schema) -> dict:
    """The schema: a dict, or the path of a YAML (or JSON) file."""
    if isinstance(schema, dict):
        return schema
    import yaml

    return yaml.safe_load(Path(schema).read_text())


def check_finite(value, path=()):
    """ConfigError naming the key of the first NaN in ``value`` (a config), or of the first
    infinity outside :data:`INFINITE_ALLOWED`."""
    if isinstance(value, dict):
        for key, item in value.items():
            check_finite(item, (*path, key))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            check_finite(item, (*path, i))
    elif isinstance(value, float) and not math.isfinite(value):
        if math.isinf(value) and tuple(p for p in path[:2] if isinstance(p, str)) in INFINITE_ALLOWED:
            return
        raise ConfigError(f"{key_path(path)}={value!r}: must be a finite number")


def check_schema(config: dict, schema, log=None) -> dict:
    """Validate ``config`` against ``schema`` (a dict, or the path of the YAML file), filling in
    its defaults; return ``config``. On the first failure (jsonschema's ``best_match``) raise a
    one-line ConfigError naming the key path, the value and the rule; the full jsonschema
    report is written to the file ``log`` (if given), whose path the message names."""
    from jsonschema.exceptions import best_match

    if not isinstance(config, dict):
        raise ConfigError(f"config must be a mapping of blocks, got {_shown(config)}")
    schema = load_schema(schema)
    validator = _validator(schema)(schema)
    error = best_match(validator.iter_errors(config))
    if error is None:
        check_finite(config)
        return config
    line = message(error)
    if log is not None:
        log = Path(log)
        log.parent.mkdir(parents=True, exist_ok=True)
        log.write_text(f"ConfigError: {line}\n\nError validating the config (jsonschema):\n{error}\n")
        line += f" (the full report: {log})"
    raise ConfigError(line)
