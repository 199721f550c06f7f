/* org.segue.test.orbit: a velocity-level skill on a planar position only (one euclidean channel
 * "position" of dim 2) that circles a fixed point: v = k (c − x) + ω R₉₀ (x − c), c = (−4, −3),
 * k = 0.2 /s, ω = 0.5 rad/s. Used as a distractor that drives part of its group's quantities
 * (tests/learn/partial_skill.sh); config: any JSON object, ignored. */
#include <segue/abi/segue.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const segue_channel_t  position_channel = {sizeof(segue_channel_t), "position",
                                                  SEGUE_GEOMETRY_EUCLIDEAN, 2, SEGUE_LEVEL_VELOCITY};
static const segue_channel_t *channels[] = {&position_channel};

static const segue_descriptor_t descriptor = {sizeof(segue_descriptor_t),
                                              "org.segue.test.orbit",
                                              "Orbit",
                                              "0.1.0",
                                              "Segue tests",
                                              "Circles the point (-4, -3) in the plane.",
                                              "{\"type\": \"object\"}",
                                              1,
                                              channels,
                                              NULL,
                                              NULL};

static void set_error(segue_error_t *err, segue_status_t code, const char *message) {
   if (err != NULL) {
      err->code = code;
      snprintf(err->message, sizeof err->message, "%s", message);
   }
}

static segue_status_t SEGUE_ABI orbit_reset(const segue_skill_t *self, segue_error_t *err) {
   (void)self;
   (void)err;
   return SEGUE_OK;
}

static segue_status_t SEGUE_ABI orbit_evaluate(const segue_skill_t *self,
                                               const segue_state_t *state,
                                               double               phase,
                                               double              *out,
                                               uint32_t             out_size,
                                               segue_error_t       *err) {
   const double center[2] = {-4.0, -3.0}, k = 0.2, omega = 0.5;
   double       dx, dy;
   (void)self;
   (void)phase;
   if (state == NULL || out == NULL || state->struct_size < SEGUE_STATE_SIZE_1_0 ||
       state->values_size != 2 || out_size != 2) {
      set_error(err, SEGUE_ERR_INVALID_ARGUMENT, "orbit: expected 2 state and 2 output values");
      return SEGUE_ERR_INVALID_ARGUMENT;
   }
   dx = state->values[0] - center[0];
   dy = state->values[1] - center[1];
   out[0] = -k * dx - omega * dy;
   out[1] = -k * dy + omega * dx;
   return SEGUE_OK;
}

static const void *SEGUE_ABI orbit_get_extension(const segue_skill_t *self, const char *id) {
   (void)self;
   (void)id;
   return NULL;
}

static void SEGUE_ABI orbit_destroy(const segue_skill_t *self) {
   free(self->plugin_data);
}

static uint32_t SEGUE_ABI get_skill_count(const segue_skill_factory_t *factory) {
   (void)factory;
   return 1;
}

static const segue_descriptor_t *SEGUE_ABI
get_skill_descriptor(const segue_skill_factory_t *factory, uint32_t index) {
   (void)factory;
   return index == 0 ? &descriptor : NULL;
}

static const segue_skill_t *SEGUE_ABI create(const segue_skill_factory_t *factory,
                                             const segue_host_t          *host,
                                             const char                  *id,
                                             const char                  *config_json,
                                             segue_error_t               *err) {
   segue_skill_t *skill;
   (void)factory;
   (void)host;
   if (id == NULL || strcmp(id, descriptor.id) != 0) {
      set_error(err, SEGUE_ERR_UNSUPPORTED, "orbit: unknown skill id");
      return NULL;
   }
   while (config_json != NULL && (*config_json == ' ' || *config_json == '\n'))
      ++config_json;
   if (config_json == NULL || *config_json != '{') {
      set_error(err, SEGUE_ERR_INVALID_CONFIG, "config: expected a JSON object");
      return NULL;
   }
   skill = (segue_skill_t *)calloc(1, sizeof *skill);
   if (skill == NULL) {
      set_error(err, SEGUE_ERR_INTERNAL, "orbit: out of memory");
      return NULL;
   }
   skill->descriptor = &descriptor;
   skill->plugin_data = skill;
   skill->reset = orbit_reset;
   skill->evaluate = orbit_evaluate;
   skill->get_extension = orbit_get_extension;
   skill->destroy = orbit_destroy;
   return skill;
}

static const segue_skill_factory_t factory = {get_skill_count, get_skill_descriptor, create};

static bool SEGUE_ABI entry_init(const char *library_path) {
   (void)library_path;
   return true;
}

static void SEGUE_ABI entry_deinit(void) {}

static const void *SEGUE_ABI entry_get_factory(const char *factory_id) {
   if (factory_id != NULL && strcmp(factory_id, SEGUE_SKILL_FACTORY_ID) == 0)
      return &factory;
   return NULL;
}

SEGUE_EXPORT const segue_entry_t segue_entry = {SEGUE_ABI_VERSION_INIT, entry_init, entry_deinit,
                                                entry_get_factory};
