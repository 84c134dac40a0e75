# The symbolic command language (seed §8, Appendix B): AST, parser, printer, validator, wire
# mapping. Grammar and semantics: docs/command_language.md.
tp_library(tp_lang
  SOURCES signature.cpp parser.cpp printer.cpp validator.cpp wire.cpp feature_label.cpp program_file.cpp
  PUBLIC_DEPS tp_transport)
