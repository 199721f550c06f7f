/* Segue skill ABI: the library entry, the only symbol a plugin exports. */
#ifndef SEGUE_ABI_ENTRY_H
#define SEGUE_ABI_ENTRY_H

#include <stdbool.h>

#include "macros.h"
#include "version.h"

SEGUE_EXTERN_C_BEGIN

/* The name of the exported symbol, for hosts that look it up. */
#define SEGUE_ENTRY_SYMBOL "segue_entry"

/* The library entry. A constant object (no code runs to produce it), so a host can read
 * abi_version right after loading, before calling anything in the library.
 * Layout rule: abi_version is the first field in every major version; the rest of this table is
 * frozen within a major version. */
typedef struct segue_entry {
   segue_version_t abi_version; /* = SEGUE_ABI_VERSION_INIT of the plugin's header */

   /* Initialises the library; `library_path` is its absolute path. Returns false if the library
    * cannot be used (the host then unloads it without calling deinit). Reference-counted: the
    * host may call init again after a successful init; each successful init is matched by one
    * deinit. Cheap: no heavy work, no threads.
    * [exclusive]: never concurrent with any other call into the library. */
   bool(SEGUE_ABI *init)(const char *library_path);

   /* Undoes one init. The last deinit happens after every instance has been destroyed.
    * [exclusive]: never concurrent with any other call into the library. */
   void(SEGUE_ABI *deinit)(void);

   /* Returns the factory `factory_id` (SEGUE_SKILL_FACTORY_ID), or NULL for an unknown id. Owned by
    * the plugin, valid until deinit. Only between init and deinit.
    * [thread-safe] */
   const void *(SEGUE_ABI *get_factory)(const char *factory_id);
} segue_entry_t;

/* Defined by each plugin (the C++ helper's SEGUE_EXPORT_SKILLS does it). */
SEGUE_EXPORT extern const segue_entry_t segue_entry;

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_ENTRY_H */
