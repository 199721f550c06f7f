/* Segue skill ABI: the skill descriptor (what a skill is and what it outputs). */
#ifndef SEGUE_ABI_DESCRIPTOR_H
#define SEGUE_ABI_DESCRIPTOR_H

#include <stddef.h>
#include <stdint.h>

#include "channel.h"
#include "macros.h"

SEGUE_EXTERN_C_BEGIN

/* Describes one skill. Owned by the plugin, immutable, valid from entry.init() until
 * entry.deinit() (factory descriptors) or until the instance is destroyed (instance descriptors).
 * Size-stamped: fields are only ever appended, and every field after `channels` is optional (a
 * reader that finds struct_size too small for it uses the documented default). All strings are
 * NUL-terminated UTF-8; optional strings may be NULL or "" (same meaning).
 * [thread-safe]: immutable, every field may be read from any thread. */
typedef struct segue_descriptor {
   uint32_t    struct_size; /* = sizeof(segue_descriptor_t) of the writer's header */
   const char *id;          /* mandatory, unique, reverse-DNS: "org.example.reach" ([a-z0-9_.-]) */
   const char *name;        /* mandatory, human-readable: "Reach" */
   const char *version;     /* mandatory, the skill's own version, "MAJOR.MINOR.PATCH" */
   const char *vendor;      /* optional */
   const char *description; /* optional, one paragraph */
   /* optional: JSON Schema (draft 2020-12) of the config object passed to create(); NULL or ""
    * means "no schema published". If present it MUST parse as a JSON object. */
   const char *config_schema_json;
   uint32_t    channel_count; /* >= 1 */
   /* `channel_count` pointers to channels, in output order. Pointers (not an array of structs) so
    * that segue_channel_t can grow without changing the stride. In a factory descriptor a
    * channel's geometry may be SEGUE_GEOMETRY_CONFIGURED and its dim SEGUE_DIM_CONFIGURED; in an
    * instance descriptor both are resolved. */
   const segue_channel_t *const *channels;

   /* ---- optional fields (1.0): default when struct_size does not cover them ---- */
   const char *url; /* homepage or documentation; default NULL */
   const char *const
       *keywords; /* NULL-terminated list, e.g. {"ds", "position", NULL}; default NULL */
} segue_descriptor_t;

/* Smallest struct_size a reader accepts: every mandatory field present. */
#define SEGUE_DESCRIPTOR_SIZE_MIN                                                                  \
   ((uint32_t)(offsetof(segue_descriptor_t, channels) + sizeof(const segue_channel_t *const *)))

/* True iff a descriptor of `struct_size` bytes contains the field `field` (for optional fields). */
#define SEGUE_DESCRIPTOR_HAS(desc, field)                                                          \
   ((desc)->struct_size >= offsetof(segue_descriptor_t, field) + sizeof((desc)->field))

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_DESCRIPTOR_H */
