#!/bin/sh
# Builds the lcm-spy types jar: lcm-gen -j, javac, jar.
# Usage: build_jar.sh LCM_GEN JAVAC JAR LCM_JAR OUTPUT WORKDIR FILE.lcm...
set -e
lcm_gen=$1 javac=$2 jar=$3 lcm_jar=$4 out=$5 work=$6
shift 6
rm -rf "$work" && mkdir -p "$work/src" "$work/classes"
"$lcm_gen" -j --jpath "$work/src" "$@" >/dev/null
"$javac" -nowarn -cp "$lcm_jar" -d "$work/classes" "$work"/src/idra/*.java
"$jar" cf "$out" -C "$work/classes" .
