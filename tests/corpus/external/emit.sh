#!/bin/sh
# A fake external scheme for the corpus: writes the file $1 as its output (to $MFV_OUT).
cat "$1" > "$MFV_OUT"
