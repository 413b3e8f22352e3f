/*
 * asmesh — adaptive meshes on evolving closed surfaces (C API).
 *
 * After V. Cristini, J. Blawzdziewicz & M. Loewenberg, "An adaptive mesh
 * algorithm for evolving surfaces: simulations of drop breakup and
 * coalescence", J. Comput. Phys. 168 (2001) 445-463.
 *
 * This header is the manual. Conventions that hold for every function:
 *
 *  - Handles are opaque (asm_mesh, asm_params, asm_series). Each has a
 *    create and a destroy function; destroy(NULL) is a no-op.
 *  - Every fallible function returns an asm_status: ASM_OK (0) or a negative
 *    ASM_E_* code. On failure asm_last_error() holds a message naming what
 *    was wrong and where (argument, vertex, triangle, file and line).
 *  - A failed call leaves its handle and the caller's arrays as they were.
 *  - Outputs come first in the argument list; a single output is named out.
 *    Arrays are copied out into caller buffers: query the count, allocate,
 *    fill. Memory the library returns is freed with asm_free().
 *  - Sizes are size_t, vertex indices int32_t (0-based), coordinates double
 *    interleaved x,y,z; flags and enumerations are passed as int32_t.
 *  - Nothing is printed; no C++ exception, abort or exit leaves the library.
 *    Diagnostics go to the optional log callback (asm_set_log_callback).
 *  - Thread safety: distinct handles may be used from distinct threads at
 *    once; one handle must not be used by two threads at a time without the
 *    host's own lock. OpenMP threads inside a call follow the host's
 *    OMP_NUM_THREADS / omp_set_num_threads (a parameter can cap them).
 *    Callbacks are always called on the thread that called the library.
 *  - Units (as in the paper): lengths in drop radius a, time in mu a/sigma,
 *    velocities in sigma/mu.
 *
 * Plain C99; compiles as C++ too.
 */
#ifndef ASMESH_ASMESH_H
#define ASMESH_ASMESH_H

#include <stddef.h>
#include <stdint.h>

#include "asmesh/asmesh_version.h"

#if defined(ASMESH_BUILDING_LIBRARY)
#define ASM_API __attribute__((visibility("default")))
#else
#define ASM_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Status codes                                                              */
/* ------------------------------------------------------------------------ */

/** Result of every fallible call: ASM_OK or one of the ASM_E_* codes. */
typedef int32_t asm_status;

#define ASM_OK 0
#define ASM_E_INVALID_ARGUMENT (-1) /**< NULL pointer, bad size or value   */
#define ASM_E_INVALID_MESH (-2)     /**< mesh violates the input rules     */
#define ASM_E_IO (-3)               /**< file cannot be opened/read/written */
#define ASM_E_FORMAT (-4)           /**< malformed file or buffer contents */
#define ASM_E_OUT_OF_MEMORY (-5)    /**< allocation failed                  */
#define ASM_E_CALLBACK (-6)         /**< a host callback returned non-zero */
#define ASM_E_NOT_CONVERGED (-7)    /**< iteration cap reached; mesh valid  */
#define ASM_E_UNSUPPORTED (-8)      /**< feature or format not available    */
#define ASM_E_INTERNAL (-9)         /**< a bug in asmesh: please report it  */
#define ASM_E_LIMIT (-10)           /**< a size cap from the params is hit  */
#define ASM_E_NOT_FOUND (-11)       /**< no field/metadata of that name     */

/** Static name of a status code ("ASM_OK", "ASM_E_FORMAT", ...); never NULL. */
ASM_API const char *asm_status_string(asm_status status);

/**
 * Message describing the last failure on the calling thread (thread-local),
 * e.g. "asm_mesh_create: triangle 17 uses vertex 40, but there are only 12
 * vertices". Never NULL; "" if nothing failed yet on this thread. The text
 * stays valid until the next failing asmesh call on the same thread.
 */
ASM_API const char *asm_last_error(void);

/* ------------------------------------------------------------------------ */
/* Version                                                                   */
/* ------------------------------------------------------------------------ */

/** Run-time version as MAJOR*10000 + MINOR*100 + PATCH (cf. ASM_VERSION). */
ASM_API uint32_t asm_version(void);

/** Run-time version string "MAJOR.MINOR.PATCH". */
ASM_API const char *asm_version_string(void);

/* ------------------------------------------------------------------------ */
/* Memory and logging                                                        */
/* ------------------------------------------------------------------------ */

/** Frees memory returned by the library (e.g. by asm_mesh_encode). NULL ok. */
ASM_API void asm_free(void *ptr);

#define ASM_LOG_ERROR 0
#define ASM_LOG_WARNING 1
#define ASM_LOG_INFO 2
#define ASM_LOG_DEBUG 3

/**
 * Log callback: level is one of ASM_LOG_*; message is valid only during the
 * call. Called on the thread that called the library.
 */
typedef void (*asm_log_fn)(int32_t level, const char *message, void *user_data);

/**
 * Installs a process-wide log callback (NULL removes it) receiving messages
 * up to max_level. The library never prints; without a callback diagnostics
 * are dropped. Safe to call from any thread.
 */
ASM_API void asm_set_log_callback(asm_log_fn fn, int32_t max_level,
                                  void *user_data);

/* ------------------------------------------------------------------------ */
/* Parameters                                                                */
/* ------------------------------------------------------------------------ */

/** Opaque set of parameters; a NULL asm_params pointer means the defaults. */
typedef struct asm_params asm_params;

/*
 * Parameter keys. Each key holds a double or an integer (see asm_param_type);
 * defaults are the paper's. New keys are only ever appended.
 */
#define ASM_PARAM_ALPHA 1            /**< double, resolution alpha (eq. 3); 0.2 */
#define ASM_PARAM_MAX_LENGTH 2       /**< double, L0 (eq. 5); 0 = volume-equivalent radius */
#define ASM_PARAM_EPSILON 3          /**< double, equilibration epsilon (eq. 11); 0.05 */
#define ASM_PARAM_RELAX_STEP 4       /**< double, relaxation step (A.1.1); 0.25 */
#define ASM_PARAM_GAP_COEFFICIENT 5  /**< double, c2 (eq. 7); 0 = no gap scale */
#define ASM_PARAM_MAX_PASSES 6       /**< int, restructuring pass cap; 100 */
#define ASM_PARAM_MAX_THREADS 7      /**< int, OpenMP thread cap; 0 = host's */
#define ASM_PARAM_MAX_VERTICES 8     /**< int, node cap for any mesh; 2e7 */
#define ASM_PARAM_DRACO_BITS 9       /**< int, Draco quantization 8..24; 0 = exact */
#define ASM_PARAM_DRACO_SPEED 10     /**< int, Draco speed 0 (best) .. 10; 5 */
#define ASM_PARAM_PLY_ASCII 11       /**< int, 1 = write ASCII PLY; 0 */
#define ASM_PARAM_COUNT_ 12          /**< one past the last key (internal) */

#define ASM_PARAM_TYPE_DOUBLE 1
#define ASM_PARAM_TYPE_INT 2

/** Creates a params object holding the defaults. */
ASM_API asm_status asm_params_create(asm_params **out);

/** Copies a params object. */
ASM_API asm_status asm_params_clone(asm_params **out, const asm_params *params);

/** Frees a params object; NULL is a no-op. */
ASM_API void asm_params_destroy(asm_params *params);

/**
 * Sets a double-valued key. Fails with ASM_E_INVALID_ARGUMENT (message naming
 * the parameter and its bounds) for an unknown key, an integer key, NaN or a
 * value outside the bounds; the object is then unchanged.
 */
ASM_API asm_status asm_params_set_double(asm_params *params, int32_t key,
                                         double value);

/** Sets an integer-valued key; same rules as asm_params_set_double. */
ASM_API asm_status asm_params_set_int(asm_params *params, int32_t key,
                                      int64_t value);

/** Reads a double key; params may be NULL (defaults). */
ASM_API asm_status asm_params_get_double(double *out, const asm_params *params,
                                         int32_t key);

/** Reads an integer key; params may be NULL (defaults). */
ASM_API asm_status asm_params_get_int(int64_t *out, const asm_params *params,
                                      int32_t key);

/** Inclusive bounds of a key (integer keys report them as doubles). */
ASM_API asm_status asm_params_bounds(double *out_min, double *out_max,
                                     int32_t key);

/** Type of a key: ASM_PARAM_TYPE_DOUBLE or ASM_PARAM_TYPE_INT. */
ASM_API asm_status asm_param_type(int32_t *out, int32_t key);

/** Static lower-case name of a key ("alpha", ...), or NULL if unknown. */
ASM_API const char *asm_param_name(int32_t key);

/* ------------------------------------------------------------------------ */
/* Meshes                                                                    */
/* ------------------------------------------------------------------------ */

/**
 * Opaque mesh: one or more closed, oriented (outward normals), manifold
 * triangulated surfaces ("drops"), their named vertex fields and metadata.
 * Surfaces are numbered 0..n-1 by their lowest vertex index.
 */
typedef struct asm_mesh asm_mesh;

/**
 * Creates a mesh from n_vertices interleaved xyz coordinates and n_triangles
 * vertex-index triples (counter-clockwise seen from outside). Checks: non-NULL
 * arrays, counts >= 4 vertices and 4 triangles and within the node cap,
 * indices in range, finite coordinates, no triangle with a repeated vertex or
 * zero area, no duplicate triangle, every edge shared by exactly two
 * triangles with opposite orientation, every vertex star a single fan, and a
 * positive enclosed volume for every surface. The first violation fails with
 * ASM_E_INVALID_MESH and a message naming the element (NULL arrays give
 * ASM_E_INVALID_ARGUMENT, counts over the node cap ASM_E_LIMIT). Arrays are
 * copied.
 */
ASM_API asm_status asm_mesh_create(asm_mesh **out, const double *xyz,
                                   size_t n_vertices, const int32_t *triangles,
                                   size_t n_triangles);

/**
 * Icosahedral sphere: the icosahedron subdivided `subdivisions` times (each
 * triangle into four) and projected onto the sphere: 12, 42, 162, 642, 2562,
 * 10242, ... vertices (10*4^k + 2). center may be NULL (origin).
 */
ASM_API asm_status asm_mesh_create_sphere(asm_mesh **out, int32_t subdivisions,
                                          double radius, const double *center);

/** Ellipsoid with semi-axes a, b, c along x, y, z: the icosahedral sphere
 *  mesh scaled. center may be NULL. */
ASM_API asm_status asm_mesh_create_ellipsoid(asm_mesh **out,
                                             int32_t subdivisions, double a,
                                             double b, double c,
                                             const double *center);

/**
 * Radius callback of a star-shaped surface: for n unit directions dirs
 * (interleaved xyz) writes n radii into out_r. Returns 0 on success; any other
 * value aborts the call with ASM_E_CALLBACK.
 */
typedef int (*asm_radius_fn)(double *out_r, const double *dirs, size_t n,
                             void *user_data);

/**
 * Star-shaped surface x = c + r(d) d: the icosahedral sphere of the given
 * subdivision level with each node moved to radius r along its direction d
 * (the paper's construction of initial meshes, Sec. 3). The callback is
 * called once with all directions. Radii must be finite and positive.
 */
ASM_API asm_status asm_mesh_create_star(asm_mesh **out, int32_t subdivisions,
                                        asm_radius_fn radius,
                                        const double *center, void *user_data);

/** Frees a mesh; NULL is a no-op. */
ASM_API void asm_mesh_destroy(asm_mesh *mesh);

/** Deep copy, with fields and metadata. */
ASM_API asm_status asm_mesh_clone(asm_mesh **out, const asm_mesh *mesh);

/** Merges the surfaces of b into a copy of a (several drops in one mesh).
 *  Fields present in both with the same components are kept (with a's
 *  flags), others dropped (each logged at ASM_LOG_WARNING); on a metadata key
 *  present in both, a's value wins. */
ASM_API asm_status asm_mesh_merge(asm_mesh **out, const asm_mesh *a,
                                  const asm_mesh *b);

/** Number of vertices. */
ASM_API asm_status asm_mesh_vertex_count(size_t *out, const asm_mesh *mesh);
/** Number of triangles. */
ASM_API asm_status asm_mesh_triangle_count(size_t *out, const asm_mesh *mesh);
/** Number of closed surfaces (connected components). */
ASM_API asm_status asm_mesh_surface_count(size_t *out, const asm_mesh *mesh);

/** Copies the vertices (3 doubles each) into out; capacity counts vertices
 *  and must be at least asm_mesh_vertex_count. */
ASM_API asm_status asm_mesh_get_vertices(double *out, size_t capacity,
                                         const asm_mesh *mesh);

/** Copies the triangles (3 int32 each); capacity counts triangles. */
ASM_API asm_status asm_mesh_get_triangles(int32_t *out, size_t capacity,
                                          const asm_mesh *mesh);

/** Copies the surface index of each vertex; capacity counts vertices. */
ASM_API asm_status asm_mesh_get_surface_ids(int32_t *out, size_t capacity,
                                            const asm_mesh *mesh);

/**
 * Replaces all vertex positions (connectivity unchanged), e.g. after the
 * host moved the nodes. n_vertices must equal the vertex count. Coordinates
 * must be finite; no triangle may become degenerate and every surface must
 * keep a positive volume. On failure the mesh is unchanged.
 */
ASM_API asm_status asm_mesh_set_vertices(asm_mesh *mesh, const double *xyz,
                                         size_t n_vertices);

/** Selects every surface in the measures below. */
#define ASM_ALL_SURFACES (-1)

/** Area of one surface (index) or of all (ASM_ALL_SURFACES). */
ASM_API asm_status asm_mesh_area(double *out, const asm_mesh *mesh,
                                 int32_t surface);
/** Enclosed volume of one surface or the sum over all. */
ASM_API asm_status asm_mesh_volume(double *out, const asm_mesh *mesh,
                                   int32_t surface);
/** Centroid (of the enclosed volume) into out[3]. */
ASM_API asm_status asm_mesh_centroid(double *out, const asm_mesh *mesh,
                                     int32_t surface);

/* ------------------------------------------------------------------------ */
/* Vertex fields                                                             */
/* ------------------------------------------------------------------------ */

/** Field flag: the field is a density whose surface integral the remesher
 *  conserves (e.g. surfactant concentration). */
#define ASM_FIELD_CONSERVED 1

/**
 * Adds a zero-initialised per-vertex field of 1..16 components. Names are
 * 1..63 characters of [A-Za-z0-9_.-] and unique; names starting with "asm_"
 * are reserved. Fields follow the vertices through every operation.
 */
ASM_API asm_status asm_mesh_field_add(asm_mesh *mesh, const char *name,
                                      int32_t components, int32_t flags);

/** Removes a field; ASM_E_NOT_FOUND if there is none of that name. */
ASM_API asm_status asm_mesh_field_remove(asm_mesh *mesh, const char *name);

/** Number of fields. */
ASM_API asm_status asm_mesh_field_count(size_t *out, const asm_mesh *mesh);

/** Name of field `index` (0-based); the string belongs to the mesh and is
 *  valid until the mesh's fields change or the mesh is destroyed. */
ASM_API asm_status asm_mesh_field_name(const char **out, const asm_mesh *mesh,
                                       size_t index);

/** Number of components of a field. */
ASM_API asm_status asm_mesh_field_components(int32_t *out,
                                             const asm_mesh *mesh,
                                             const char *name);

/** Flags of a field (ASM_FIELD_*). */
ASM_API asm_status asm_mesh_field_flags(int32_t *out, const asm_mesh *mesh,
                                        const char *name);

/** Copies a field's values (vertex-major: components of vertex 0 first);
 *  capacity counts doubles and must be >= vertices * components. */
ASM_API asm_status asm_mesh_field_get(double *out, size_t capacity,
                                      const asm_mesh *mesh, const char *name);

/** Sets a field's values; n_values must equal vertices * components and all
 *  values must be finite. */
ASM_API asm_status asm_mesh_field_set(asm_mesh *mesh, const char *name,
                                      const double *values, size_t n_values);

/* ------------------------------------------------------------------------ */
/* Metadata (string key/value pairs stored with the mesh, e.g. "time")      */
/* ------------------------------------------------------------------------ */

/** Sets (or, with value NULL, removes) a metadata entry. Keys as field
 *  names; values are UTF-8 strings of at most 65535 bytes. */
ASM_API asm_status asm_mesh_set_metadata(asm_mesh *mesh, const char *key,
                                         const char *value);

/** Looks a metadata value up; the string belongs to the mesh. */
ASM_API asm_status asm_mesh_get_metadata(const char **out, const asm_mesh *mesh,
                                         const char *key);

/** Number of metadata entries. */
ASM_API asm_status asm_mesh_metadata_count(size_t *out, const asm_mesh *mesh);

/** Key of metadata entry `index` (entries are sorted by key). */
ASM_API asm_status asm_mesh_metadata_key(const char **out, const asm_mesh *mesh,
                                         size_t index);

/* ------------------------------------------------------------------------ */
/* Mesh I/O                                                                  */
/* ------------------------------------------------------------------------ */

#define ASM_FORMAT_AUTO 0 /**< from the file name's extension */
#define ASM_FORMAT_OBJ 1  /**< Wavefront .obj (v/f records)   */
#define ASM_FORMAT_OFF 2  /**< .off                           */
#define ASM_FORMAT_PLY 3  /**< .ply ASCII or binary LE/BE (read), see ASM_PARAM_PLY_ASCII (write) */
#define ASM_FORMAT_VTP 4  /**< VTK XML PolyData .vtp (write only) */
#define ASM_FORMAT_DRACO 5 /**< Google Draco .drc             */

/**
 * Reads a mesh file and validates it as asm_mesh_create does. Format errors
 * name the file and line (or byte offset); header counts beyond the node cap
 * (ASM_PARAM_MAX_VERTICES) or beyond what the file's size can hold are
 * refused before anything is allocated. PLY vertex properties other than
 * x,y,z and Draco generic attributes become fields. params may be NULL.
 */
ASM_API asm_status asm_mesh_read(asm_mesh **out, const char *path,
                                 int32_t format, const asm_params *params);

/**
 * Writes a mesh. OBJ/OFF hold geometry only; PLY and VTP also hold every
 * field (VTP as point data, with the surface ids); Draco holds every field
 * and the metadata. Draco: ASM_PARAM_DRACO_BITS = 0 writes exactly (bit for
 * bit, vertex and triangle order kept); 8..24 quantizes positions to that
 * many bits and compresses with edgebreaker (vertex order is restored on
 * reading; triangle order is not kept).
 */
ASM_API asm_status asm_mesh_write(const asm_mesh *mesh, const char *path,
                                  int32_t format, const asm_params *params);

/**
 * Encodes a mesh as Draco into a new buffer (free it with asm_free), with the
 * same rules as asm_mesh_write for ASM_FORMAT_DRACO.
 */
ASM_API asm_status asm_mesh_encode(void **out, size_t *out_size,
                                   const asm_mesh *mesh,
                                   const asm_params *params);

/** Decodes a Draco buffer produced by asm_mesh_encode or any Draco encoder. */
ASM_API asm_status asm_mesh_decode(asm_mesh **out, const void *data,
                                   size_t size, const asm_params *params);

/** Time series of VTK XML files: one .vtp per frame and a .pvd index. */
typedef struct asm_series asm_series;

/**
 * Starts a series: frames are written as DIR/PREFIX_000000.vtp, ... and the
 * collection as DIR/PREFIX.pvd, rewritten after every frame so that it is
 * always complete. The directory must exist.
 */
ASM_API asm_status asm_series_create(asm_series **out, const char *directory,
                                     const char *prefix);

/** Writes one frame at the given time (times must not decrease). */
ASM_API asm_status asm_series_write(asm_series *series, const asm_mesh *mesh,
                                    double time);

/** Frees a series handle (the files stay); NULL is a no-op. */
ASM_API void asm_series_destroy(asm_series *series);

#ifdef __cplusplus
}
#endif

#endif /* ASMESH_ASMESH_H */
