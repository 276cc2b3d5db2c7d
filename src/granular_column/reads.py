"""What a workflow script reads of a config block, declared once, beside the code that reads it.

A rule hands its script the part of a config block that the script reads, as one param built
from the declaration (``scene=RUN.of(config["nonlinear"])``). Snakemake's params trigger
compares that param as text, so a change to a declared key reruns the rule, and a change to
any other key of the block reruns nothing. The script gets only the declared keys: one that
starts reading a key it does not declare fails with a KeyError at once, and declaring it (a
change to the library, the rule's code hash) makes its changes rerun the rule from then on.
"""

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Keys:
    """The keys of a config block that one script reads.

    ``names`` are read whole and must be there; ``optional`` are read whole, with their default
    where the block lacks them; ``parts`` are nested blocks read in part (each by its own
    Keys; a nested block that is absent or empty reads as ``{}``). ``without``, in place of ``names``,
    reads every key of the block but these (for a block all of whose settings a run depends on).
    """

    names: tuple = ()
    optional: dict = field(default_factory=dict)
    parts: dict = field(default_factory=dict)
    without: tuple | None = None

    def of(self, block):
        """The declared part of ``block``, in the order declared (``without``: the block's own),
        then the optional keys and the parts: the same text for the same values, as Snakemake's
        params trigger compares them."""
        if self.without is not None:
            read = {k: v for k, v in block.items() if k not in self.without and k not in self.parts}
        else:
            read = {name: block[name] for name in self.names}
        read.update({name: block.get(name, default) for name, default in self.optional.items()})
        for name, keys in self.parts.items():
            read[name] = keys.of(block[name]) if block.get(name) else {}
        return read

    def declared(self):
        """Every key this declaration reads by name (nested ones as ``block.key``), sorted;
        a ``without`` declaration reads the block's other keys, not named here."""
        found = [*self.names, *self.optional]
        for name, keys in self.parts.items():
            found += [f"{name}.{key}" for key in keys.declared()] or [name]
        return sorted(found)

    def plus(self, *names, **optional):
        """These keys and ``names`` (read whole) and ``optional`` (with their defaults)."""
        return Keys((*self.names, *names), {**self.optional, **optional}, self.parts, self.without)

    def minus(self, *names):
        """These keys but ``names``."""
        return Keys(
            tuple(n for n in self.names if n not in names),
            {k: v for k, v in self.optional.items() if k not in names},
            {k: v for k, v in self.parts.items() if k not in names},
            self.without,
        )
