/* escape.c — see escape.h. */
#include "escape.h"

#include <string.h>

size_t escape_utf8_length(const char *s)
{
	const unsigned char *u = (const unsigned char *)s;
	unsigned c = u[0];
	if (c < 0x80)
		return c ? 1 : 0;
	size_t n = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
	if (!n)
		return 0;   /* a continuation byte, 0xc0/0xc1 (overlong), or past U+10FFFF */
	unsigned long cp = c & (0x7f >> n);
	for (size_t i = 1; i < n; i++) {
		if ((u[i] & 0xc0) != 0x80)
			return 0;   /* cut short (a NUL included) */
		cp = cp << 6 | (u[i] & 0x3f);
	}
	static const unsigned long least[5] = {0, 0, 0x80, 0x800, 0x10000};
	if (cp < least[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff) || cp == 0xfffe || cp == 0xffff)
		return 0;
	return n;
}

/* A byte no literal of the language can hold as it is: a control character or DEL. */
static int control(unsigned char c)
{
	return c < 0x20 || c == 0x7f;
}

/* Writes the next character of *s as text (a control character or a byte of invalid UTF-8
 * as \ooo) and advances *s past it. */
static void put_shown(FILE *fp, const char **s)
{
	unsigned char c = (unsigned char)**s;
	size_t n = escape_utf8_length(*s);
	if (!n || control(c)) {
		fprintf(fp, "\\%03o", c);
		++*s;
		return;
	}
	fwrite(*s, 1, n, fp);
	*s += n;
}

/* One byte inside single quotes (gnuplot, Octave): ' is doubled. */
static void put_quoted(FILE *fp, char c)
{
	if (c == '\'')
		fputc(c, fp);
	fputc(c, fp);
}

void escape_gnuplot(FILE *fp, const char *s)
{
	fputc('\'', fp);
	while (*s) {
		if (*s == '\'')
			put_quoted(fp, *s++);
		else
			put_shown(fp, &s);
	}
	fputc('\'', fp);
}

void escape_octave(FILE *fp, const char *s)
{
	int exact = 1;
	for (const char *c = s; *c;) {
		size_t n = escape_utf8_length(c);
		if (!n || control((unsigned char)*c)) {
			exact = 0;
			break;
		}
		c += n;
	}
	if (exact) {
		fputc('\'', fp);
		for (; *s; s++)
			put_quoted(fp, *s);
		fputc('\'', fp);
		return;
	}
	/* a concatenation of quoted runs and char(N) for the bytes no quotes can hold */
	fputc('[', fp);
	int open = 0, first = 1;
	while (*s) {
		size_t n = escape_utf8_length(s);
		if (!n || control((unsigned char)*s)) {
			fprintf(fp, "%s%schar(%u)", open ? "'" : "", first ? "" : " ", (unsigned char)*s);
			open = 0;
			s++;
		} else {
			if (!open)
				fputs(first ? "'" : " '", fp);
			open = 1;
			for (size_t i = 0; i < n; i++, s++)
				put_quoted(fp, *s);
		}
		first = 0;
	}
	fputs(open ? "']" : "]", fp);
}

void escape_octave_comment(FILE *fp, const char *s)
{
	while (*s)
		put_shown(fp, &s);
}

void escape_json(FILE *fp, const char *s)
{
	fputc('"', fp);
	while (*s) {
		unsigned char c = (unsigned char)*s;
		size_t n = escape_utf8_length(s);
		if (c == '"' || c == '\\') {
			fprintf(fp, "\\%c", c);
			s++;
		} else if (c < 0x20 || c == 0x7f) {
			fprintf(fp, "\\u%04x", c);
			s++;
		} else if (!n) {
			fputs("\\ufffd", fp);
			s++;
		} else if (n == 3 && !memcmp(s, "\xe2\x80\xa8", 3)) {
			fputs("\\u2028", fp);
			s += 3;
		} else if (n == 3 && !memcmp(s, "\xe2\x80\xa9", 3)) {
			fputs("\\u2029", fp);
			s += 3;
		} else {
			fwrite(s, 1, n, fp);
			s += n;
		}
	}
	fputc('"', fp);
}

void escape_csv(FILE *fp, const char *s)
{
	if (!strpbrk(s, "\",\r\n")) {
		fputs(s, fp);
		return;
	}
	fputc('"', fp);
	for (; *s; s++) {
		if (*s == '"')
			fputc('"', fp);
		fputc(*s, fp);
	}
	fputc('"', fp);
}

void escape_c_string(FILE *fp, const char *s)
{
	fputc('"', fp);
	for (const char *start = s; *s; s++) {
		unsigned char c = (unsigned char)*s;
		if (c == '"' || c == '\\')
			fprintf(fp, "\\%c", c);
		else if (c == '?' && s > start && s[-1] == '?')
			fputs("\\?", fp);   /* the second ? of a pair: no ?? reaches the source */
		else if (c < 0x20 || c >= 0x7f)
			fprintf(fp, "\\%03o", c);
		else
			fputc(c, fp);
	}
	fputc('"', fp);
}

void escape_c_comment(FILE *fp, const char *s)
{
	while (*s) {
		char c = *s;
		if (c == '*' && (s[1] == '/' || s[1] == '\0')) {
			fputs("* ", fp);
			s++;
		} else if ((c == '/' && s[1] == '*') || (c == '?' && s[1] == '?')) {
			fputc(c, fp);
			fputc(' ', fp);
			s++;
		} else {
			put_shown(fp, &s);
		}
	}
}

void escape_xml(FILE *fp, const char *s)
{
	while (*s) {
		unsigned char c = (unsigned char)*s;
		const char *entity = c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '"' ? "&quot;"
		                   : c == '\'' ? "&apos;" : c == '\t' ? "&#9;" : c == '\n' ? "&#10;" : c == '\r' ? "&#13;" : NULL;
		if (entity) {
			fputs(entity, fp);
			s++;
		} else
			put_shown(fp, &s);   /* other control characters cannot appear in XML 1.0 at all */
	}
}
