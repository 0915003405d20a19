/* fuzz_workdir.c — the fuzz targets' scratch folder (fuzz_workdir.h). */
#define _XOPEN_SOURCE 700
#include "fuzz_workdir.h"

#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { MAX_NETLISTS = 64 };

static char workdir[4096];
/* The netlists, read once: reset writes them back without reading netlists/ again. */
static struct {
	char name[256];
	char *text;
	size_t len;
} netlists[MAX_NETLISTS];
static int n_netlists;

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
	(void)st;
	(void)flag;
	if (ftw->level > 0)
		remove(path);
	return 0;
}

/* Everything inside dir (not dir itself), symbolic links not followed. */
static void empty_dir(const char *dir)
{
	nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static void remove_workdir(void)
{
	empty_dir(workdir);
	rmdir(workdir);
}

/* Folders portnet-fuzz.PID in tmp whose process is gone. */
static void remove_stale(const char *tmp)
{
	DIR *d = opendir(tmp);
	if (!d)
		return;
	struct dirent *de;
	char path[4400];
	while ((de = readdir(d))) {
		char *end;
		if (strncmp(de->d_name, "portnet-fuzz.", 13))
			continue;
		long pid = strtol(de->d_name + 13, &end, 10);
		if (*end || pid <= 0 || kill((pid_t)pid, 0) == 0 || errno != ESRCH)
			continue;
		snprintf(path, sizeof path, "%s/%s", tmp, de->d_name);
		empty_dir(path);
		rmdir(path);
	}
	closedir(d);
}

static char *read_whole(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	char *text = NULL;
	size_t cap = 0, n = 0, got;
	char buf[8192];
	while (f && (got = fread(buf, 1, sizeof buf, f)) > 0) {
		if (n + got > cap) {
			cap = 2 * (n + got);
			char *grown = realloc(text, cap);
			if (!grown)
				break;
			text = grown;
		}
		memcpy(text + n, buf, got);
		n += got;
	}
	if (f)
		fclose(f);
	*len = n;
	return text;
}

static void read_netlists(void)
{
	const char *dir = getenv("PORTNET_NETLISTS");
	if (!dir)
		dir = "netlists";
	DIR *d = opendir(dir);
	if (!d)
		return;
	struct dirent *de;
	char from[4400];
	while ((de = readdir(d)) && n_netlists < MAX_NETLISTS) {
		size_t len = strlen(de->d_name);
		if (len < 4 || len >= sizeof netlists[0].name || strcmp(de->d_name + len - 3, ".pn")
		    || !strncmp(de->d_name, "fuzz", 4))
			continue;
		snprintf(from, sizeof from, "%s/%s", dir, de->d_name);
		strcpy(netlists[n_netlists].name, de->d_name);
		netlists[n_netlists].text = read_whole(from, &netlists[n_netlists].len);
		n_netlists++;
	}
	closedir(d);
}

static void write_netlists(void)
{
	char to[4400];
	for (int i = 0; i < n_netlists; i++) {
		snprintf(to, sizeof to, "%s/%s", workdir, netlists[i].name);
		FILE *f = fopen(to, "wb");
		if (f) {
			if (netlists[i].len)
				fwrite(netlists[i].text, 1, netlists[i].len, f);
			fclose(f);
		}
	}
}

const char *fuzz_workdir_init(void)
{
	const char *tmp = getenv("TMPDIR");
	if (!tmp)
		tmp = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
	remove_stale(tmp);
	char base[4096];
	if (!realpath(tmp, base)) {
		perror("fuzz: TMPDIR");
		exit(1);
	}
	snprintf(workdir, sizeof workdir, "%s/portnet-fuzz.%ld", base, (long)getpid());
	empty_dir(workdir);
	rmdir(workdir);
	if (mkdir(workdir, 0700)) {
		perror("fuzz: mkdir");
		exit(1);
	}
	atexit(remove_workdir);
	read_netlists();
	write_netlists();
	return workdir;
}

void fuzz_workdir_reset(void)
{
	empty_dir(workdir);
	write_netlists();
}
