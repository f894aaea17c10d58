/* What libkcbp_collision.so exports besides its plugin registration: control of kcbp's build
 * cache, as mj_clearCache and mj_setCacheCapacity control MuJoCo's asset cache. The cache keeps
 * the BVHs of meshes that no live model uses any more, so that compiling a model again (or
 * another with the same mesh and build settings) reuses them; see plugin/README.md.
 * Find them with dlsym on the library that registered kcbp.collision
 * (dlopen(path, RTLD_NOLOAD | RTLD_NOW)), or through kcbp.plugin in Python. Thread-safe. */
#ifndef KCBP_COLLISION_API_H_
#define KCBP_COLLISION_API_H_
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Forgets every cached BVH and the last released model build: later compiles build afresh.
 * BVHs in use stay with their models (and are shared with new models while they live). */
__attribute__((visibility("default"))) void kcbp_clear_build_cache(void);

/* Bounds the bytes of cached BVHs that no live model uses (default 256 MiB; 0 keeps none) and
 * returns the bound before. */
__attribute__((visibility("default"))) size_t kcbp_set_build_cache_capacity(size_t bytes);

#ifdef __cplusplus
}
#endif
#endif
