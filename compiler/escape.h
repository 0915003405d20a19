/* escape.h — one writer per output language for text portnet does not choose itself: file
 * names and command lines as typed, netlist names and strings, units, titles and legends.
 * Everything such a string becomes in a gnuplot script, an Octave/MATLAB script, JSON, CSV or
 * generated C goes through these, so that no byte of it can end a literal or a comment and
 * be read as code (docs/SECURITY.md).
 *
 * Each writes s to fp and nothing else; s is a C string, so NUL never arrives (the lexer
 * refuses it in a netlist, and the command line cannot hold one). Where a language cannot
 * hold a byte (a control character in a gnuplot string, invalid UTF-8 in JSON) the writer
 * says what it does instead. Errors on fp are the caller's to find (outfile_commit). */
#ifndef PORTNET_ESCAPE_H
#define PORTNET_ESCAPE_H

#include <stddef.h>
#include <stdio.h>

/* The length (1 to 4) of the well-formed UTF-8 sequence at s, or 0 when s starts with a byte
 * that is not one: a stray continuation byte, an overlong form, a surrogate (U+D800..DFFF),
 * past U+10FFFF, cut short, or the noncharacters U+FFFE and U+FFFF (not allowed in XML, so
 * not in the SVG gnuplot writes). s[0] == 0 gives 0. */
size_t escape_utf8_length(const char *s);

/* A gnuplot single-quoted string, quotes included: ' is doubled, and nothing else is special
 * in single quotes (no backslash escapes, no `command` or @macro substitution, # and ; are
 * text). A newline would end the command, and gnuplot passes bytes through into the SVG (an
 * XML file), so control characters and invalid UTF-8 are shown as text: \ooo (octal). */
void escape_gnuplot(FILE *fp, const char *s);

/* An Octave/MATLAB character row vector, as an expression: 'text' with ' doubled (nothing
 * else is special in single quotes: % and ... are text there, \ is not an escape); a control
 * character or an invalid UTF-8 byte is spliced in exactly, as ['a' char(10) 'b']. */
void escape_octave(FILE *fp, const char *s);

/* Text inside an Octave/MATLAB % comment: a newline or carriage return would end it (and
 * start code), so control characters and invalid UTF-8 are shown as \ooo; the text never
 * stands alone on a line, so it cannot open a %{ block comment. */
void escape_octave_comment(FILE *fp, const char *s);

/* A JSON string (RFC 8259), quotes included: " and \ escaped, control characters as \u00XX,
 * U+2028 and U+2029 as \u2028 and \u2029 (line ends to JavaScript); JSON is UTF-8 only, so a
 * byte that is not well-formed UTF-8 becomes U+FFFD (the replacement character). */
void escape_json(FILE *fp, const char *s);

/* A CSV field (RFC 4180): as it is, or quoted when it holds " , CR or LF, with " doubled.
 * Other bytes pass through: CSV has no escapes. */
void escape_csv(FILE *fp, const char *s);

/* Text for an XML 1.0 element or attribute value (either quote): & < > " ' as entities, tab,
 * line feed and carriage return as character references (kept even in an attribute); the other
 * control characters, which XML 1.0 cannot hold even as references, and invalid UTF-8 are
 * shown as \ooo. (JUnit reports, cli_test.c.) */
void escape_xml(FILE *fp, const char *s);

/* A C string literal, quotes included: " and \ escaped, every byte outside printable ASCII as
 * a three-digit octal escape (so a following digit cannot join it), and ? after ? as \? (no
 * trigraph such as ??/ can form, even under -trigraphs or -std=c99). */
void escape_c_string(FILE *fp, const char *s);

/* Text inside a C block comment: no star-slash can form (a * before / or at the end of s
 * is followed by a space), no slash-star either (-Wcomment), ?? is written "? ?" (-Wtrigraphs:
 * ??/ before a line end), control characters and invalid UTF-8 are shown as \ooo. */
void escape_c_comment(FILE *fp, const char *s);

#endif
