/* sha256.h — SHA-256 (FIPS 180-4), for the provenance emit-c records in a generated header:
 * the digest of each netlist file the model was compiled from. */
#ifndef PORTNET_SHA256_H
#define PORTNET_SHA256_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
	uint32_t h[8];
	uint64_t length;          /* bytes so far */
	unsigned char block[64];
	size_t used;              /* bytes in block */
} Sha256;

void sha256_init(Sha256 *s);
void sha256_update(Sha256 *s, const void *data, size_t len);
/* The digest as 64 lowercase hex digits and a NUL. */
void sha256_hex(Sha256 *s, char out[65]);
/* The digest of a whole file into out; -1 (out untouched) when it cannot be read. */
int sha256_file(const char *path, char out[65]);

#endif
