/* `idra-report suite DIR`: the table of a variant suite. Every folder
 * DIR/RUN/ that holds an experiment file (experiment.ini, copied there by
 * scripts/experiment.sh) and its summary (summary.tsv) is one row: the
 * variant's name, split and class, the target, the net (its file's base name: the feed), and
 * R1-R4 as median [min, max] over its seeds. Printed, and written as
 * DIR/suite.tsv and DIR/suite.json (tools/plot/suite.py draws the figure
 * from the TSV). */
#ifndef IDRA_REPORT_SUITE_H
#define IDRA_REPORT_SUITE_H

/* 0 done, 1 a run without a complete summary (the rest is reported), 2 bad DIR. */
int suite_report(const char *dir);

#endif
