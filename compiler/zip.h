/* zip.h — a ZIP archive of stored (uncompressed) files, as an FMU is (FMI 2.0 section 2.3:
 * a zip file; APPNOTE.TXT 6.3, PKWARE: local headers, the central directory, its end
 * record), with each file's CRC-32. Times are 1980-01-01 00:00, so the archive of the same
 * files is the same bytes. */
#ifndef PORTNET_ZIP_H
#define PORTNET_ZIP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct {
	const char *name;         /* path inside the archive, '/' separated */
	const unsigned char *data;
	size_t size;
} ZipEntry;

/* CRC-32 (IEEE 802.3, reflected, as zip uses it) of data. */
uint32_t zip_crc32(const unsigned char *data, size_t size);
/* Writes the archive of the n entries to fp; errors on fp are the caller's to find. Returns
 * -1 when an entry or the archive is too large for a zip without the Zip64 extension. */
int zip_write(FILE *fp, const ZipEntry *entries, int n);

#endif
