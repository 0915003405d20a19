/* zip.c — stored ZIP archives (zip.h), little-endian fields as APPNOTE.TXT 4.3 lays them out. */
#include "zip.h"

#include <string.h>

uint32_t zip_crc32(const unsigned char *data, size_t size)
{
	uint32_t crc = 0xffffffffu;
	for (size_t i = 0; i < size; i++) {
		crc ^= data[i];
		for (int k = 0; k < 8; k++)
			crc = crc & 1 ? (crc >> 1) ^ 0xedb88320u : crc >> 1;
	}
	return crc ^ 0xffffffffu;
}

static void put16(FILE *fp, unsigned v)
{
	fputc((int)(v & 0xff), fp);
	fputc((int)((v >> 8) & 0xff), fp);
}

static void put32(FILE *fp, uint32_t v)
{
	put16(fp, v & 0xffff);
	put16(fp, v >> 16);
}

/* The fields a local header and a central directory entry share, from "version needed". */
static void put_common(FILE *fp, const ZipEntry *e, uint32_t crc)
{
	put16(fp, 10);                 /* version needed: 1.0, stored */
	put16(fp, 0);                  /* flags */
	put16(fp, 0);                  /* method: stored */
	put16(fp, 0);                  /* time 00:00 */
	put16(fp, (0 << 9) | (1 << 5) | 1);   /* date 1980-01-01 */
	put32(fp, crc);
	put32(fp, (uint32_t)e->size);  /* compressed size */
	put32(fp, (uint32_t)e->size);
	put16(fp, (unsigned)strlen(e->name));
	put16(fp, 0);                  /* extra field length */
}

int zip_write(FILE *fp, const ZipEntry *entries, int n)
{
	uint32_t offsets[256], crcs[256], at = 0, directory = 0;
	if (n > 256)
		return -1;
	for (int i = 0; i < n; i++) {
		size_t len = strlen(entries[i].name);
		if (entries[i].size > 0xfffffff0u || len > 0xffff || (uint64_t)at + 30 + len + entries[i].size > 0xfffffff0u)
			return -1;
		offsets[i] = at;
		crcs[i] = zip_crc32(entries[i].data, entries[i].size);
		put32(fp, 0x04034b50);
		put_common(fp, &entries[i], crcs[i]);
		fwrite(entries[i].name, 1, len, fp);
		fwrite(entries[i].data, 1, entries[i].size, fp);
		at += (uint32_t)(30 + len + entries[i].size);
	}
	for (int i = 0; i < n; i++) {
		size_t len = strlen(entries[i].name);
		put32(fp, 0x02014b50);
		put16(fp, (3 << 8) | 10);      /* made by: Unix, 1.0 */
		put_common(fp, &entries[i], crcs[i]);
		put16(fp, 0);                  /* comment length */
		put16(fp, 0);                  /* disk number */
		put16(fp, 0);                  /* internal attributes */
		put32(fp, (uint32_t)0100644 << 16);   /* external: a regular file, rw-r--r-- */
		put32(fp, offsets[i]);
		fwrite(entries[i].name, 1, len, fp);
		directory += (uint32_t)(46 + len);
	}
	put32(fp, 0x06054b50);
	put16(fp, 0);
	put16(fp, 0);
	put16(fp, (unsigned)n);
	put16(fp, (unsigned)n);
	put32(fp, directory);
	put32(fp, at);
	put16(fp, 0);
	return 0;
}
