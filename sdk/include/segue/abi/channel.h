/* Segue skill ABI: output channels (what a skill drives, and in which geometry). */
#ifndef SEGUE_ABI_CHANNEL_H
#define SEGUE_ABI_CHANNEL_H

#include <stddef.h>
#include <stdint.h>

#include "macros.h"

SEGUE_EXTERN_C_BEGIN

/* Geometry of the quantity a channel is bound to. Stored as int32_t in the structs. */
typedef int32_t segue_geometry_t;
enum {
   SEGUE_GEOMETRY_CONFIGURED = 0,      /* factory descriptor only: chosen by the config at create */
   SEGUE_GEOMETRY_EUCLIDEAN = 1,       /* R^dim, dim >= 1 */
   SEGUE_GEOMETRY_UNIT_QUATERNION = 2, /* S^3, dim == 4, stored scalar-first (w, x, y, z) */
   SEGUE_GEOMETRY_UNIT_VECTOR = 3      /* S^(dim-1), dim == 2 or 3 */
};

/* What a channel's output means. */
typedef int32_t segue_level_t;
enum {
   /* A desired point of the quantity: `dim` values (a unit quaternion or unit vector for those
    * geometries). */
   SEGUE_LEVEL_TARGET = 1,
   /* A tangent vector (rate): euclidean `dim` values; unit quaternion 3 values (world-frame
    * rotation-vector rate, rad/s); unit vector dim 2: 1 value (angle rate), dim 3: 3 values
    * (angular velocity). */
   SEGUE_LEVEL_VELOCITY = 2
};

/* Factory descriptor only: the dimension is chosen by the config at create. */
#define SEGUE_DIM_CONFIGURED 0u

/* One output channel. Size-stamped: fields are only ever appended (minor versions).
 * [thread-safe]: immutable, owned by the plugin with the descriptor that points to it. */
typedef struct segue_channel {
   uint32_t         struct_size; /* = sizeof(segue_channel_t) of the writer's header */
   const char      *name;        /* non-empty, unique within the skill, e.g. "position" */
   segue_geometry_t geometry;    /* SEGUE_GEOMETRY_* */
   uint32_t         dim;         /* ambient dimension of the quantity value */
   segue_level_t    level;       /* SEGUE_LEVEL_* */
} segue_channel_t;

/* Smallest struct_size a reader accepts (every 1.0 field present). */
#define SEGUE_CHANNEL_SIZE_1_0                                                                     \
   ((uint32_t)(offsetof(segue_channel_t, level) + sizeof(segue_level_t)))

/* Number of values `evaluate` writes for a channel, or 0 if the combination is invalid or not yet
 * resolved (geometry or dim configured). */
static inline uint32_t
segue_channel_output_size(segue_geometry_t geometry, uint32_t dim, segue_level_t level) {
   switch (geometry) {
   case SEGUE_GEOMETRY_EUCLIDEAN:
      if (dim < 1)
         return 0;
      return (level == SEGUE_LEVEL_TARGET || level == SEGUE_LEVEL_VELOCITY) ? dim : 0;
   case SEGUE_GEOMETRY_UNIT_QUATERNION:
      if (dim != 4)
         return 0;
      return level == SEGUE_LEVEL_TARGET ? 4u : (level == SEGUE_LEVEL_VELOCITY ? 3u : 0u);
   case SEGUE_GEOMETRY_UNIT_VECTOR:
      if (dim != 2 && dim != 3)
         return 0;
      if (level == SEGUE_LEVEL_TARGET)
         return dim;
      if (level == SEGUE_LEVEL_VELOCITY)
         return dim == 2 ? 1u : 3u;
      return 0;
   default:
      return 0;
   }
}

SEGUE_EXTERN_C_END

#endif /* SEGUE_ABI_CHANNEL_H */
