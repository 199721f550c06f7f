/* Segue skill ABI: status codes and the caller-owned error message. */
#ifndef SEGUE_ABI_STATUS_H
#define SEGUE_ABI_STATUS_H

#include <stdint.h>

#include "macros.h"

SEGUE_EXTERN_C_BEGIN

/* Every fallible ABI call returns a status (or NULL plus a status in the error record).
 * Codes are stable: new codes may be added in a minor version; a host treats an unknown non-zero
 * code like SEGUE_ERR_INTERNAL. */
typedef int32_t segue_status_t;

enum {
   SEGUE_OK = 0,
   SEGUE_ERR_INVALID_ARGUMENT =
       1, /* NULL pointer, wrong size, non-finite input, phase outside [0,1] */
   SEGUE_ERR_INVALID_CONFIG = 2, /* create(): config is malformed or violates the schema */
   SEGUE_ERR_BAD_STATE = 3,      /* call out of lifecycle order, or instance failed before */
   SEGUE_ERR_UNSUPPORTED = 4,    /* unknown skill id or feature */
   SEGUE_ERR_INTERNAL = 5,       /* unexpected failure (e.g. an exception caught at the boundary) */
   SEGUE_ERR_NUMERICAL = 6       /* the skill could not produce finite outputs for this input */
};

/* Size of the message buffer, including the terminating NUL. Frozen within a major version. */
#define SEGUE_ERROR_MESSAGE_SIZE 512

/* Error record. Owned by the caller (the host), which passes it to a call; the plugin fills it on
 * failure. Plugins MUST accept err == NULL (then they report only the status). On failure the
 * plugin sets `code` to the returned status and writes a NUL-terminated UTF-8 message into
 * `message`, truncated to fit. On success the plugin leaves the record untouched.
 * [instance-thread]: one record per call; never shared between concurrent calls. */
typedef struct segue_error {
   segue_status_t code;
   char           message[SEGUE_ERROR_MESSAGE_SIZE];
} segue_error_t;

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_STATUS_H */
