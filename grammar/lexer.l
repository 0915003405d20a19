/* lexer.l — the portnet scanner (flex, reentrant, bridged to the pure bison parser).
 *
 * Tokens: numbers, strings, unit expressions (one token: N*m/rad, g*m^2), names and
 * keywords, punctuation and `--`. Every token's Span is set in YY_USER_ACTION (line and
 * column 1-based, a tab is one column). Lexical errors (stray bytes, a number out of range,
 * an unterminated string) are reported here and scanning goes on. The lexer also counts
 * open ( [ { and, past PARSE_MAX_DEPTH, reports the error and ends the input, so that no
 * input can overflow the parser's stack; it ends the input too once diag has seen more
 * than max_errors errors. */
%top{
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ast_build.h"
#include "parser.h"
}

%{
static void advance(ParseCtx *ctx, Span *span, const char *text, int len);
static void rescan(ParseCtx *ctx, Span *span, const char *text, int len);
static int token(ParseCtx *ctx, const Span *span, int kind);
static int word(ParseCtx *ctx, YYSTYPE *val, const Span *span, const char *text, int len);
static int number(ParseCtx *ctx, YYSTYPE *val, const Span *span, const char *text, int len);
static int string(ParseCtx *ctx, YYSTYPE *val, const Span *span, const char *text, int len,
                  int terminated);
static int open_bracket(ParseCtx *ctx, const Span *span, int c);
static int close_bracket(ParseCtx *ctx, const Span *span, int c);
static void stray(ParseCtx *ctx, const Span *span, const char *text, int len);
static void end_of_file(ParseCtx *ctx, Span *span);

#define YY_USER_ACTION advance(yyextra, yylloc, yytext, (int)yyleng);
#define YY_FATAL_ERROR(msg) die("scanner: %s", msg)
%}

%option reentrant bison-bridge bison-locations noyywrap nounput noinput nodefault
%option 8bit warn never-interactive
%option extra-type="ParseCtx *"

DIGIT     [0-9]
EXPONENT  [eE][+-]?{DIGIT}+
NUMBER    ({DIGIT}+(\.{DIGIT}*)?|\.{DIGIT}+){EXPONENT}?
WORD      [A-Za-z_][A-Za-z0-9_]*
WORDCHAR  [A-Za-z0-9_]
 /* The unit names: the one list to extend. They are reserved words (see LANGUAGE.md). */
UNITNAME  (Hz|kHz|rpm|rad|mrad|urad|deg|mm|cm|m|km|um|g|kg|N|mN|s|ms|us|min|h)
UNITATOM  {UNITNAME}(\^-?{DIGIT}+)?
UNIT      {UNITATOM}([*/]{UNITATOM})*
 /* A byte that starts no token. */
STRAY     [^ \t\r\n\f\v#"A-Za-z0-9_.;,()\[\]{}=:+\-*/^%]

%%

%{
	if (yyextra->start_token) {
		int start = yyextra->start_token;
		yyextra->start_token = 0;
		*yylloc = (Span){ yyextra->file, 1, 1, 1, 1, 0, 0 };
		return start;
	}
	if (yyextra->pending_semicolon) {
		/* an unterminated string swallowed the rest of its line, and with it the ';' */
		yyextra->pending_semicolon = 0;
		yylloc->first_column = yylloc->last_column;
		yylloc->first_offset = yylloc->last_offset;
		return token(yyextra, yylloc, ';');
	}
%}

[ \t\r\n\f\v]+      ;
"#"[^\n]*           ;

{NUMBER}            return number(yyextra, yylval, yylloc, yytext, (int)yyleng);

\"([^"\\\n]|\\.)*\"     return string(yyextra, yylval, yylloc, yytext, (int)yyleng, 1);
\"([^"\\\n]|\\.)*\\?    return string(yyextra, yylval, yylloc, yytext, (int)yyleng, 0);

{UNIT}              { yylval->str = arena_strndup(yyextra->arena, yytext, yyleng);
                      return token(yyextra, yylloc, TOK_UNIT); }
 /* A unit runs into a name (g*mass, N*m/radius): the unit ends before the last * or /. */
{UNIT}[*/]{UNITNAME}{WORDCHAR}+ {
                      int n = (int)yyleng - 1;
                      while (yytext[n] != '*' && yytext[n] != '/')
                          n--;
                      rescan(yyextra, yylloc, yytext, n);
                      yyless(n);
                      yylval->str = arena_strndup(yyextra->arena, yytext, (size_t)n);
                      return token(yyextra, yylloc, TOK_UNIT); }
{WORD}              return word(yyextra, yylval, yylloc, yytext, (int)yyleng);

"--"                return token(yyextra, yylloc, TOK_DASHDASH);
"->"                return token(yyextra, yylloc, TOK_ARROW);
[(\[{]              return open_bracket(yyextra, yylloc, yytext[0]);
[)\]}]              return close_bracket(yyextra, yylloc, yytext[0]);
[;,=:.+\-*/^%]      return token(yyextra, yylloc, yytext[0]);

{STRAY}+            stray(yyextra, yylloc, yytext, (int)yyleng);

<<EOF>>             { end_of_file(yyextra, yylloc); return token(yyextra, yylloc, TOK_YYEOF); }

%%

static void advance(ParseCtx *ctx, Span *span, const char *text, int len)
{
	span->file = ctx->file;
	span->first_line = ctx->line;
	span->first_column = ctx->col;
	span->first_offset = ctx->offset;
	for (int i = 0; i < len; i++) {
		if (text[i] == '\n') {
			ctx->line++;
			ctx->col = 1;
		} else {
			ctx->col++;
		}
	}
	ctx->offset += len;
	span->last_line = ctx->line;
	span->last_column = ctx->col;
	span->last_offset = ctx->offset;
}

/* The action keeps only len bytes of the match (yyless): move back and advance again. */
static void rescan(ParseCtx *ctx, Span *span, const char *text, int len)
{
	ctx->line = span->first_line;
	ctx->col = span->first_column;
	ctx->offset = span->first_offset;
	advance(ctx, span, text, len);
}

/* Every token goes out through here: it is remembered for error messages, and once the
 * parse has been abandoned the parser only sees the end of the input. */
static int token(ParseCtx *ctx, const Span *span, int kind)
{
	const Diag *diag = ctx->diag;
	if (diag->max_errors > 0 && diag->errors > diag->max_errors)
		ctx->aborted = 1;
	if (ctx->aborted)
		return TOK_YYEOF;
	ctx->tok[2] = ctx->tok[1];
	ctx->tok[1] = ctx->tok[0];
	ctx->tok[0] = (LexToken){ kind, *span };
	return kind;
}

#define LEX_ERROR(ctx, span, ...) \
	do { \
		Loc loc_ = ast_loc((ctx), *(span)); \
		diag_error((ctx)->diag, &loc_, __VA_ARGS__); \
	} while (0)

/* Sorted by name for bsearch. */
static const struct Keyword { const char *name; int kind; } keywords[] = {
	{ "analysis", TOK_ANALYSIS }, { "at", TOK_AT }, { "clamp", TOK_CLAMP },
	{ "connect", TOK_CONNECT }, { "for", TOK_FOR }, { "frame", TOK_FRAME }, { "free", TOK_FREE },
	{ "include", TOK_INCLUDE },
	{ "input", TOK_INPUT }, { "instance", TOK_INSTANCE }, { "mate", TOK_MATE },
	{ "module", TOK_MODULE }, { "motor", TOK_MOTOR }, { "on", TOK_ON },
	{ "output", TOK_OUTPUT }, { "param", TOK_PARAM }, { "port", TOK_PORT },
	{ "rotate", TOK_ROTATE }, { "uncertain", TOK_UNCERTAIN }, { "varying", TOK_VARYING }, { "wire", TOK_WIRE },
};

static int keyword_cmp(const void *key, const void *entry)
{
	return strcmp(key, ((const struct Keyword *)entry)->name);
}

/* Keywords carry their own name as value, so that the grammar can use some as names. */
static int word(ParseCtx *ctx, YYSTYPE *val, const Span *span, const char *text, int len)
{
	char *name = arena_strndup(ctx->arena, text, (size_t)len);
	const struct Keyword *k = bsearch(name, keywords, sizeof keywords / sizeof *keywords,
	                                  sizeof *keywords, keyword_cmp);
	val->str = k ? k->name : name;
	return token(ctx, span, k ? k->kind : TOK_IDENT);
}

static int number(ParseCtx *ctx, YYSTYPE *val, const Span *span, const char *text, int len)
{
	char *copy = arena_strndup(ctx->arena, text, (size_t)len);
	double value = strtod(copy, NULL);
	if (isinf(value))
		LEX_ERROR(ctx, span, "number '%.40s%s' is out of range", copy, len > 40 ? "..." : "");
	val->number = (Number){ value, copy };
	return token(ctx, span, TOK_NUMBER);
}

/* text includes the opening quote, and the closing one when terminated. Only \" and \\
 * are escapes; anything else after a backslash is an error. */
static int string(ParseCtx *ctx, YYSTYPE *val, const Span *span, const char *text, int len,
                  int terminated)
{
	if (!terminated) {
		LEX_ERROR(ctx, span, "unterminated string: missing '\"' before the end of the line");
		ctx->pending_semicolon = 1;
	}
	int end = terminated ? len - 1 : len;
	char *s = arena_alloc(ctx->arena, (size_t)len), *out = s;
	for (int i = 1; i < end; i++) {
		unsigned char c = (unsigned char)text[i];
		if (c == '\\' && i + 1 < end && (text[i + 1] == '"' || text[i + 1] == '\\')) {
			*out++ = text[++i];
			continue;
		}
		Span at = *span;
		at.first_column += i;
		at.first_offset += i;
		at.last_column = at.first_column + 1;
		at.last_offset = at.first_offset + 1;
		char shown[8];
		if (c == '\\' && i + 1 < end) {
			snprintf(shown, sizeof shown, "\\%c", text[i + 1]);
			at.last_column++;
			at.last_offset++;
			LEX_ERROR(ctx, &at, "unknown escape '%s' in string (only \\\" and \\\\ are escapes)", shown);
		} else if (c < 0x20 || c == 0x7f) {
			snprintf(shown, sizeof shown, "\\x%02x", c);
			LEX_ERROR(ctx, &at, "stray character '%s' in string", shown);
		}
		*out++ = (char)c;
	}
	*out = '\0';
	val->str = s;
	return token(ctx, span, TOK_STRING);
}

static int open_bracket(ParseCtx *ctx, const Span *span, int c)
{
	if (++ctx->depth > PARSE_MAX_DEPTH) {
		int blocks = c == '{' || ctx->n_open >= PARSE_MAX_DEPTH;
		LEX_ERROR(ctx, span, "%s nested too deeply (limit %d)",
		          blocks ? "blocks" : "expression", PARSE_MAX_DEPTH);
		ctx->aborted = 1;
	}
	return token(ctx, span, c);
}

static int close_bracket(ParseCtx *ctx, const Span *span, int c)
{
	if (ctx->depth > 0)
		ctx->depth--;
	return token(ctx, span, c);
}

/* One error for a run of bytes that start no token, naming the first: printable ASCII and
 * whole UTF-8 characters as they are, other bytes as \xNN. */
static void stray(ParseCtx *ctx, const Span *span, const char *text, int len)
{
	const unsigned char *u = (const unsigned char *)text;
	char shown[8];
	int k = u[0] < 0xc2 || u[0] > 0xf4 ? 1 : u[0] < 0xe0 ? 2 : u[0] < 0xf0 ? 3 : 4;
	int valid = k > 1 && k <= len;
	for (int i = 1; valid && i < k; i++)
		valid = (u[i] & 0xc0) == 0x80;
	if (u[0] > 0x20 && u[0] < 0x7f)
		snprintf(shown, sizeof shown, "%c", u[0]);
	else if (valid)
		snprintf(shown, sizeof shown, "%.*s", k, text);
	else
		snprintf(shown, sizeof shown, "\\x%02x", u[0]);
	LEX_ERROR(ctx, span, "stray character '%s'", shown);
}

/* The end of the input is placed just after the last token, where a missing ';' or '}'
 * would go (or at 1:1 in an empty file). */
static void end_of_file(ParseCtx *ctx, Span *span)
{
	Span last = ctx->tok[0].span;
	if (!last.file)
		last = (Span){ ctx->file, 1, 1, 1, 1, 0, 0 };
	*span = last;
	span->first_line = last.last_line;
	span->first_column = last.last_column;
	span->first_offset = last.last_offset;
}
