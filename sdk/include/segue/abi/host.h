/* Segue skill ABI: what the host offers a plugin. */
#ifndef SEGUE_ABI_HOST_H
#define SEGUE_ABI_HOST_H

#include "macros.h"
#include "version.h"

SEGUE_EXTERN_C_BEGIN

/* Passed to factory.create(). Owned by the host; valid until the instance created with it is
 * destroyed. The function table is frozen: new host capabilities are host extensions by id.
 * [thread-safe]: the data fields are immutable. */
typedef struct segue_host {
   segue_version_t abi_version; /* the host's ABI version */
   void           *host_data;   /* reserved for the host; a plugin MUST NOT touch it */
   const char     *name;        /* e.g. "segue", never NULL */
   const char     *version;     /* the host program's version, never NULL */

   /* Returns the host extension `id` (e.g. "segue.log/1"), or NULL if the host has none by that
    * id. The pointer stays valid as long as the host struct does. A plugin MUST NOT call host
    * functions from inside factory.create().
    * [thread-safe] */
   const void *(SEGUE_ABI *get_extension)(const struct segue_host *host, const char *id);
} segue_host_t;

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_HOST_H */
