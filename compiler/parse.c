/* parse.c — runs the scanner (grammar/lexer.l) and the parser (grammar/parser.y) over a
 * file or a string and hands back the tree; see parse_file in ast.h. */
#include "ast.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ast_build.h"
#include "parser.h"
#include "lexer.h"

/* Parses text[0..len) (NUL bytes included: they are reported as stray characters).
 * start is 0 for a file, TOK_START_EXPR for a single expression. */
static int parse_text(Arena *arena, Diag *diag, const char *name, const char *text, size_t len,
                      int start, Unit *unit, Expr **expr)
{
	int errors = diag->errors;
	ParseCtx *ctx = arena_alloc(arena, sizeof *ctx);
	ctx->arena = arena;
	ctx->diag = diag;
	ctx->file = arena_strdup(arena, name);
	ctx->src = text;
	ctx->src_len = (int)len;
	ctx->start_token = start;
	ctx->line = ctx->col = 1;
	if (unit) {
		unit->path = ctx->file;
		unit->n_stmts = 0;
		unit->stmts = NULL;
	}
	diag_add_source(diag, ctx->file, text, len);
	if (len > INT_MAX / 2) {
		diag_error(diag, NULL, "'%s' is too large to parse (%zu bytes)", name, len);
		return -1;
	}
	if (yylex_init_extra(ctx, &ctx->scanner) != 0)
		die("cannot create the scanner: %s", strerror(errno));
	YY_BUFFER_STATE buffer = yy_scan_bytes(text, (int)len, ctx->scanner);
	int status = yyparse(ctx);
	/* An error just before the end hides the end from the error reporter (bison reports
	 * nothing until three tokens have been read after an error): say what is unclosed. */
	if (status != 0 && !ctx->aborted && ctx->tok[0].kind == TOK_YYEOF)
		ast_report_unclosed(ctx, ctx->tok[0].span);
	yy_delete_buffer(buffer, ctx->scanner);
	yylex_destroy(ctx->scanner);
	if (unit) {
		unit->n_stmts = ctx->n_stmts;
		unit->stmts = ctx->stmts;
	}
	if (expr)
		*expr = ctx->expr;
	return status == 0 && diag->errors == errors ? 0 : -1;
}

/* Opens path for reading if it is a regular file. O_NONBLOCK first, so that a FIFO nobody
 * writes to cannot block the open; *type names what else it is (errno EINVAL then). */
static FILE *open_regular(const char *path, const char **type)
{
	*type = NULL;
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
	if (fd < 0)
		return NULL;
	struct stat st;
	if (fstat(fd, &st) == 0 && !S_ISREG(st.st_mode)) {
		*type = S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISCHR(st.st_mode) ? "a character device"
		        : S_ISDIR(st.st_mode) ? "a directory" : S_ISBLK(st.st_mode) ? "a block device" : "a socket";
		close(fd);
		errno = EINVAL;
		return NULL;
	}
	int flags = fcntl(fd, F_GETFL);
	if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK)) {
		int saved = errno;
		close(fd);
		errno = saved;
		return NULL;
	}
	FILE *f = fdopen(fd, "rb");
	if (!f)
		close(fd);
	return f;
}

/* Reads the whole file into a malloc'd buffer; NULL with errno set on failure (*type set when
 * path is not a regular file). */
static char *read_file(const char *path, size_t *len, const char **type)
{
	FILE *f = open_regular(path, type);
	if (!f)
		return NULL;
	size_t cap = 1 << 16, n = 0;
	char *buf = malloc(cap);
	while (buf) {
		n += fread(buf + n, 1, cap - n, f);
		if (n < cap)
			break;
		if (cap >= PARSE_MAX_FILE_BYTES) {   /* /dev/zero, or a file that is not a netlist */
			free(buf);
			fclose(f);
			errno = EFBIG;
			return NULL;
		}
		char *bigger = realloc(buf, cap *= 2);
		if (!bigger)
			free(buf);
		buf = bigger;
	}
	int failed = !buf || ferror(f);
	int saved = errno;
	fclose(f);
	if (failed) {
		free(buf);
		errno = saved ? saved : EIO;
		return NULL;
	}
	*len = n;
	return buf;
}

int parse_file(Arena *arena, Diag *diag, const char *path, const Loc *from_loc, Unit *unit)
{
	size_t len;
	errno = 0;
	const char *type;
	char *text = read_file(path, &len, &type);
	if (!text) {
		if (type)
			diag_error(diag, from_loc, "cannot read '%s': it is %s, not a regular file", path, type);
		else if (errno == EFBIG)
			diag_error(diag, from_loc, "cannot read '%s': more than %d MB, too large for a netlist", path,
			           PARSE_MAX_FILE_BYTES >> 20);
		else
			diag_error(diag, from_loc, "cannot read '%s': %s", path, strerror(errno));
		unit->path = arena_strdup(arena, path);
		unit->n_stmts = 0;
		unit->stmts = NULL;
		return -1;
	}
	int status = parse_text(arena, diag, path, text, len, 0, unit, NULL);
	free(text);
	return status;
}

int parse_string(Arena *arena, Diag *diag, const char *name, const char *text, Unit *unit)
{
	return parse_text(arena, diag, name, text, strlen(text), 0, unit, NULL);
}

Expr *parse_expr_string(Arena *arena, Diag *diag, const char *name, const char *text)
{
	Expr *expr = NULL;
	if (parse_text(arena, diag, name, text, strlen(text), TOK_START_EXPR, NULL, &expr) != 0)
		return NULL;
	return expr;
}
