/*
 * cli_doc.h - a Markdown and an HTML file written at once (prefix
 * cli_doc_): headings, paragraphs, list items, code, tables and figures go
 * to both, the HTML escaped. The reports (cli_render.c) are written
 * through it.
 *
 * Invariant: in_list is 1 between the first list item and the next
 * element that is not one (which closes the list in both files).
 */
#ifndef RG_CLI_DOC_H
#define RG_CLI_DOC_H

#include "durable.h"

typedef struct {
    rgd_file md, html; /* report.md and report.html, open */
    int in_list;       /* 1 inside a list */
} cli_doc;

/* Close an open list. */
void cli_doc_end_list(cli_doc *r);
/* A heading of level 1.. */
void cli_doc_h(cli_doc *r, int level, const char *text);

/* word appended to the list in buf (len bytes), after ", " unless the list
 * is empty; cut at len like snprintf. */
void cli_doc_list_add(char *buf, size_t len, const char *word);
/* A paragraph, and a list item, of printf-formatted text. */
void cli_doc_p(cli_doc *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void cli_doc_li(cli_doc *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* A line of code. */
void cli_doc_code(cli_doc *r, const char *text);
/* A table row of n cells (head: the heading row, which opens the table);
 * cli_doc_table_end closes the table. */
void cli_doc_row(cli_doc *r, int head, int n, const char *const *cells);
void cli_doc_table_end(cli_doc *r);
/* A figure: the image src with its caption. */
void cli_doc_img(cli_doc *r, const char *src, const char *caption);

#endif
