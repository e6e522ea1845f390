/* sha256.h — the SHA-256 digest (FIPS PUB 180-4), for the provenance
 * lines of files a tool writes: the hex digest of an input file is what
 * `sha256sum FILE` prints, so a reader can check which inputs a result
 * came from. */
#ifndef HCT_SHA256_H
#define HCT_SHA256_H

#include <stddef.h>
#include <stdint.h>

struct hct_sha256 {
	uint32_t h[8];
	uint64_t bytes;          /* message length so far */
	unsigned char blk[64];   /* the partial block */
	size_t nblk;
};

void hct_sha256_init(struct hct_sha256 *c);
void hct_sha256_update(struct hct_sha256 *c, const void *data, size_t n);
/* The digest as 64 lowercase hex digits and a terminator. */
void hct_sha256_hex(struct hct_sha256 *c, char hex[65]);

/* The digest of the file at path (HCT_EIO naming it when unreadable). */
int hct_sha256_file(const char *path, char hex[65]);

#endif
