"""A stand-in of Snakemake's ``snakemake`` object, so that a workflow script runs outside the
workflow (after PyPSA-Eur's ``mock_snakemake``, scripts/_helpers.py).

Every script of scripts/ ends with::

    if __name__ == "__main__":
        if "snakemake" not in globals():  # run alone, not by the workflow
            from granular_column.pipeline.mock import mock_snakemake

            snakemake = mock_snakemake("make_table")
        main(...)

Under Snakemake the script gets Snakemake's own object and this module is never imported; run
alone (``python scripts/make_table.py``, or under a debugger) it gets the job that Snakemake
would run: the workflow is built from the repository's Snakefile and config.yaml, and the
rule's input, output, params, log, wildcards, resources and threads are those of the job.
Arguments on the command line, ``KEY=VALUE``, override the config where KEY is a top-level
key of config.yaml (as ``snakemake --config`` does), and set a wildcard of the rule otherwise::

    python scripts/simulate.py scene=decay alpha=2 results_dir=/tmp/run

Paths come back absolute (relative ones are the repository's), and the folders of the outputs
and logs are made. Snakemake is imported inside the function only: the library never needs it.
The code hash of a rule (``provenance``) leaves this module out: it does not run in a job.
"""

import os
import sys
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]  # the repository: src/granular_column/pipeline/..


@contextmanager
def _cwd(path):
    """Run the block in ``path`` (Snakemake reads the configfile relative to the workdir)."""
    before = Path.cwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(before)


def split_argv(argv, config_keys):
    """``KEY=VALUE`` arguments as (wildcards, config overrides): KEY a top-level key of the
    config goes to the config (VALUE parsed as ``snakemake --config`` does), any other KEY
    names a wildcard."""
    from snakemake.cli import parse_config

    wildcards, overrides = {}, []
    for entry in argv:
        key, sep, value = entry.partition("=")
        if not sep:
            raise SystemExit(f"{entry!r}: arguments are KEY=VALUE (a wildcard or a config key)")
        if key in config_keys:
            overrides.append(entry)
        else:
            wildcards[key] = value
    return wildcards, parse_config(overrides)


def build_workflow(config=None, root=ROOT, configfiles=()):
    """The workflow of the Snakefile in ``root``, read as ``snakemake`` would read it there,
    with ``config`` (a dict) over its config files (``configfiles`` after config.yaml)."""
    from snakemake.api import Workflow
    from snakemake.logging import LoggerManager, logger
    from snakemake.settings.types import (
        ConfigSettings,
        DAGSettings,
        OutputSettings,
        ResourceSettings,
        StorageSettings,
        WorkflowSettings,
    )

    root = Path(root).resolve()
    workflow = Workflow(
        config_settings=ConfigSettings(
            configfiles=[Path(f).resolve() for f in configfiles], config=dict(config or {})
        ),
        resource_settings=ResourceSettings(),
        workflow_settings=WorkflowSettings(),
        storage_settings=StorageSettings(),
        dag_settings=DAGSettings(rerun_triggers=[]),
        storage_provider_settings=dict(),
        logger_manager=LoggerManager(logger=logger, settings=OutputSettings(quiet={"all"})),
    )
    with _cwd(root):
        workflow.include(root / "Snakefile")
    return workflow


def job_of(workflow, rulename, wildcards, root=ROOT):
    """The job of rule ``rulename`` of ``workflow`` at ``wildcards`` (a dict), its input, output
    and log paths absolute (relative ones are those of ``root``)."""
    import snakemake.api  # noqa: F401  (first: snakemake.dag and snakemake.workflow import each other)
    from snakemake.dag import DAG
    from snakemake.jobs import Job

    rule = workflow.get_rule(rulename)
    if set(rule.wildcard_names) != set(wildcards):
        raise SystemExit(
            f"rule {rulename} has the wildcards {sorted(rule.wildcard_names)}, given {sorted(wildcards)}"
        )
    workflow.global_resources = {}
    with _cwd(root):
        job = Job(rule, DAG(workflow, rules=[rule]), wildcards)
        for files in (job.input, job.output, job.log):
            for i, path in enumerate(files):
                files[i] = str((Path(root) / path).resolve())
    return job


def mock_snakemake(rulename, *, argv=None, config=None, root=ROOT, **wildcards):
    """Snakemake's ``snakemake`` object for the job of rule ``rulename`` with ``wildcards``
    (their defaults: the script's own; ``argv``, by default the command line's, may set them
    and override the config, and ``config`` overrides it too)."""
    import snakemake.api  # noqa: F401  (first: snakemake.dag and snakemake.workflow import each other)
    import yaml
    from snakemake.script import Snakemake

    root = Path(root).resolve()
    argv = sys.argv[1:] if argv is None else argv
    given, overrides = split_argv(argv, set(yaml.safe_load((root / "config.yaml").read_text())))
    overrides.update(config or {})
    workflow = build_workflow(overrides, root)
    wildcards = {**wildcards, **given}
    job = job_of(workflow, rulename, wildcards, root)
    for path in [*job.output, *job.log]:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    return Snakemake(
        job.input,
        job.output,
        job.params,
        job.wildcards,
        job.threads,
        job.resources,
        job.log,
        workflow.config,
        job.rule.name,
        None,
    )
