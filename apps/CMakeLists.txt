# The phigamma command-line program (thin: parse, build, call the library, write files).
