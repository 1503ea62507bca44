/*
 * cli_paper.h - `roughgas paper` (cmd_paper.c: the runs, figures and report
 * of Gayen & Alam 2008) and `roughgas report` (cmd_report.c: the report
 * again from a finished paper directory). The study itself is library code
 * (paper.h, claims.h); see docs/paper.md.
 */
#ifndef RG_CLI_PAPER_H
#define RG_CLI_PAPER_H

/* argv without "roughgas paper" / "roughgas report"; the exit status. */
int cli_paper(int argc, char **argv);
int cli_report(int argc, char **argv);

#endif
