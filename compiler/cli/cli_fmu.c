/* cli_fmu.c — `portnet emit-fmu`'s packaging (cli.h): the FMU's files written to a temporary
 * folder, the shared library built there by the C compiler ($CC, else cc; no shell between),
 * and the zip (compiler/zip.c) written whole or not at all. FMI 2.0 section 2.3: the archive
 * holds modelDescription.xml, binaries/linux64/NAME.so and sources/. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "diag.h"
#include "emit_fmu.h"
#include "zip.h"

typedef struct {
	const char *name;         /* inside the archive */
	const char *path;         /* in the temporary folder */
} Member;

static int write_text(const char *path, void (*writer)(FILE *, const EmitC *), const EmitC *e)
{
	FILE *fp = fopen(path, "w");
	if (!fp)
		return -1;
	writer(fp, e);
	return fclose(fp) ? -1 : 0;
}

static void fmi2_writer(FILE *fp, const EmitC *e)
{
	(void)e;
	emit_fmu_fmi2_header(fp);
}

static unsigned char *slurp(const char *path, size_t *size)
{
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return NULL;
	size_t cap = 1 << 16, len = 0, got;
	unsigned char *data = malloc(cap);
	while (data && (got = fread(data + len, 1, cap - len, fp)) > 0) {
		len += got;
		if (len == cap) {
			unsigned char *bigger = realloc(data, cap *= 2);
			if (!bigger)
				free(data);
			data = bigger;
		}
	}
	fclose(fp);
	*size = len;
	return data;
}

/* $CC (split at spaces, as make does: "ccache gcc") or cc, then args; 0 when it exits 0. */
static int compile_library(Arena *arena, const char *dir, const char *name)
{
	const char *cc = getenv("CC");
	char *words = arena_strdup(arena, cc && *cc ? cc : "cc");
	const char *argv[48];
	int n = 0;
	for (char *w = strtok(words, " "); w && n < 32; w = strtok(NULL, " "))
		argv[n++] = w;
	const char *fixed[] = {"-std=c99", "-O2", "-fPIC", "-shared", "-fvisibility=hidden", "-o",
	                       arena_printf(arena, "%s/%s.so", dir, name), arena_printf(arena, "%s/fmu_%s.c", dir, name),
	                       arena_printf(arena, "%s/%s.c", dir, name)};
	for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
		argv[n++] = fixed[i];
	argv[n] = NULL;
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		execvp(argv[0], (char *const *)argv);
		_exit(127);
	}
	int status;
	if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status)) {
		diag_line(stderr, "portnet: error: emit-fmu: '%s' could not build the FMU's shared library", argv[0]);
		return -1;
	}
	return 0;
}

static int package(const char *path, const Member *members, int n)
{
	ZipEntry entries[8];
	unsigned char *data[8] = {0};
	int status = 0;
	for (int i = 0; i < n && !status; i++) {
		data[i] = slurp(members[i].path, &entries[i].size);
		entries[i].name = members[i].name;
		entries[i].data = data[i];
		status = data[i] ? 0 : -1;
	}
	OutFile out;
	if (!status && !outfile_open(&out, path)) {
		if (zip_write(out.fp, entries, n)) {
			diag_line(stderr, "portnet: error: emit-fmu: the FMU would be too large for a zip file");
			outfile_abort(&out);
			status = -1;
		} else
			status = outfile_commit(&out);
	} else
		status = -1;
	for (int i = 0; i < n; i++)
		free(data[i]);
	return status;
}

int cli_fmu_package(Arena *arena, const char *path, const EmitC *e)
{
#if !defined __linux__ || !defined __x86_64__
	diag_line(stderr, "portnet: error: emit-fmu builds binaries/linux64 only, on 64-bit x86 Linux");
	return -1;
#endif
	const char *tmp = getenv("TMPDIR");
	char *dir = arena_printf(arena, "%s/portnet-fmu-XXXXXX", tmp && *tmp ? tmp : "/tmp");
	if (!mkdtemp(dir)) {
		diag_line(stderr, "portnet: error: emit-fmu: no temporary folder: %s", strerror(errno));
		return -1;
	}
	Member m[] = {
		{"modelDescription.xml", arena_printf(arena, "%s/modelDescription.xml", dir)},
		{arena_printf(arena, "binaries/linux64/%s.so", e->name), arena_printf(arena, "%s/%s.so", dir, e->name)},
		{arena_printf(arena, "sources/%s.h", e->name), arena_printf(arena, "%s/%s.h", dir, e->name)},
		{arena_printf(arena, "sources/%s.c", e->name), arena_printf(arena, "%s/%s.c", dir, e->name)},
		{arena_printf(arena, "sources/fmu_%s.c", e->name), arena_printf(arena, "%s/fmu_%s.c", dir, e->name)},
		{"sources/fmi2.h", arena_printf(arena, "%s/fmi2.h", dir)},
	};
	enum { N = sizeof m / sizeof m[0] };
	int status = write_text(m[0].path, emit_fmu_description, e) || write_text(m[2].path, emit_c_header, e) ||
	             write_text(m[3].path, emit_c_source, e) || write_text(m[4].path, emit_fmu_source, e) ||
	             write_text(m[5].path, fmi2_writer, e);
	if (status)
		diag_line(stderr, "portnet: error: emit-fmu: writing in '%s' failed: %s", dir, strerror(errno));
	else
		status = compile_library(arena, dir, e->name) || package(path, m, N);
	for (int i = 0; i < N; i++)
		unlink(m[i].path);
	rmdir(dir);
	return status ? -1 : 0;
}
