/* Segue skill ABI: the version handshake. */
#ifndef SEGUE_ABI_VERSION_H
#define SEGUE_ABI_VERSION_H

#include <stdbool.h>
#include <stdint.h>

#include "macros.h"

SEGUE_EXTERN_C_BEGIN

/* The ABI version this header describes. A host and a plugin are compatible iff their majors are
 * equal; minors only add (see docs/abi.md, "Versioning"). */
#define SEGUE_ABI_VERSION_MAJOR 1u
#define SEGUE_ABI_VERSION_MINOR 0u
#define SEGUE_ABI_VERSION_REVISION 0u

/* The layout of this struct is frozen for every major version: it is the first field of
 * segue_entry_t, and a host reads it before it reads or calls anything else. */
typedef struct segue_version {
   uint32_t major;    /* incompatible changes */
   uint32_t minor;    /* backwards-compatible additions */
   uint32_t revision; /* fixes, no layout change */
} segue_version_t;

#define SEGUE_ABI_VERSION_INIT                                                                     \
   { SEGUE_ABI_VERSION_MAJOR, SEGUE_ABI_VERSION_MINOR, SEGUE_ABI_VERSION_REVISION }

/* True iff a peer that speaks `v` can be used with this header. */
static inline bool segue_version_is_compatible(segue_version_t v) {
   return v.major == SEGUE_ABI_VERSION_MAJOR;
}

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_VERSION_H */
