/*
 * cli_doc.c - a Markdown and an HTML file written at once (see cli_doc.h).
 */
#include "cli_doc.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static void html_esc(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '<') fputs("&lt;", f);
        else if (*s == '>') fputs("&gt;", f);
        else if (*s == '&') fputs("&amp;", f);
        else fputc(*s, f);
    }
}

void cli_doc_end_list(cli_doc *r)
{
    if (r->in_list) {
        fputs("\n", r->md.f);
        fputs("</ul>\n", r->html.f);
        r->in_list = 0;
    }
}

void cli_doc_h(cli_doc *r, int level, const char *text)
{
    cli_doc_end_list(r);
    for (int i = 0; i < level; i++) fputc('#', r->md.f);
    fprintf(r->md.f, " %s\n\n", text);
    fprintf(r->html.f, "<h%d>", level);
    html_esc(r->html.f, text);
    fprintf(r->html.f, "</h%d>\n", level);
}

/* A paragraph (li = 0) or a list item (li = 1) of printf-formatted text. */
static void cli_doc_vtext(cli_doc *r, int li, const char *fmt, va_list ap)
{
    char buf[8192];
    vsnprintf(buf, sizeof buf, fmt, ap);
    if (!li) {
        cli_doc_end_list(r);
    } else if (!r->in_list) {
        fputs("<ul>\n", r->html.f);
        r->in_list = 1;
    }
    fprintf(r->md.f, li ? "- %s\n" : "%s\n\n", buf);
    fputs(li ? "<li>" : "<p>", r->html.f);
    html_esc(r->html.f, buf);
    fputs(li ? "</li>\n" : "</p>\n", r->html.f);
}

void cli_doc_p(cli_doc *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_doc_vtext(r, 0, fmt, ap);
    va_end(ap);
}

void cli_doc_li(cli_doc *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_doc_vtext(r, 1, fmt, ap);
    va_end(ap);
}

void cli_doc_code(cli_doc *r, const char *text)
{
    cli_doc_end_list(r);
    fprintf(r->md.f, "    %s\n\n", text);
    fputs("<pre>", r->html.f);
    html_esc(r->html.f, text);
    fputs("</pre>\n", r->html.f);
}

void cli_doc_row(cli_doc *r, int head, int n, const char *const *cells)
{
    cli_doc_end_list(r);
    fputs("|", r->md.f);
    for (int k = 0; k < n; k++) fprintf(r->md.f, " %s |", cells[k]);
    fputs("\n", r->md.f);
    if (head) {
        fputs("|", r->md.f);
        for (int k = 0; k < n; k++) fputs("---|", r->md.f);
        fputs("\n", r->md.f);
        fputs("<table>\n", r->html.f);
    }
    fputs("<tr>", r->html.f);
    for (int k = 0; k < n; k++) {
        fputs(head ? "<th>" : "<td>", r->html.f);
        html_esc(r->html.f, cells[k]);
        fputs(head ? "</th>" : "</td>", r->html.f);
    }
    fputs("</tr>\n", r->html.f);
}

void cli_doc_table_end(cli_doc *r)
{
    fputs("\n", r->md.f);
    fputs("</table>\n", r->html.f);
}

void cli_doc_img(cli_doc *r, const char *src, const char *caption)
{
    cli_doc_end_list(r);
    fprintf(r->md.f, "![%s](%s)\n\n*%s*\n\n", caption, src, caption);
    fprintf(r->html.f, "<figure><img src=\"%s\" alt=\"", src);
    html_esc(r->html.f, caption);
    fputs("\" style=\"max-width:100%\"><figcaption>", r->html.f);
    html_esc(r->html.f, caption);
    fputs("</figcaption></figure>\n", r->html.f);
}

void cli_doc_list_add(char *buf, size_t len, const char *word)
{
    size_t n = strlen(buf);
    snprintf(buf + n, len - n, "%s%s", n ? ", " : "", word);
}
