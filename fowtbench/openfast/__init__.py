"""OpenFAST interoperability: read decks of any input-format version (openfast-io where
it reads the version, a keyword reader otherwise), compute the whole-system mass
properties ElastoDyn implies, write a fowtbench case, read OpenFAST outputs (.out, .outb)
and write .outb.

Section readers in their own modules: :mod:`.aerodyn` (AeroDyn main, blade and airfoil files,
v15 and v4/v5 key names), :mod:`.inflowwind` (InflowWind -> [wind]), :mod:`.aero_import`
(AeroDyn + InflowWind -> [rotor] aero = "elements" and [wind]), :mod:`.servodyn`.

Entry points: :func:`import_openfast` (``fowtbench import-openfast``),
:func:`read_openfast_output`, :func:`read_deck`, :func:`natural_periods`, :func:`write_outb`.
"""
from .deck import read_deck
from .importer import OpenFASTImportWarning, import_openfast
from .inputfile import OpenFASTInputError
from .natural import natural_periods
from .outputs import read_openfast_output, write_outb

__all__ = ["OpenFASTImportWarning", "OpenFASTInputError", "import_openfast", "natural_periods", "read_deck",
           "read_openfast_output", "write_outb"]
