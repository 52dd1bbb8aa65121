/* pdrnav plugin ABI, version 1.5: heading-aiding plugins and context classifiers. Pure C
 * (C99 and C++).
 *
 * A plugin is a shared library exporting exactly one symbol, pdrnav_plugin_entry(), which
 * returns a static descriptor. The host checks the descriptor's ABI version and size, then
 * calls create() once per configured instance, handing in a table of host services.
 * docs/plugin-guide.md describes the lifecycle; this header is the contract.
 *
 * Units and frames are pdrnav's (docs/conventions.md): SI; world ENU, origin at the start
 * point; body FLU; attitude q_nb (body -> world). Headings are compass radians, clockwise
 * from north; heading increments and rates of turn are clockwise-positive.
 *
 * Versioning
 *  - The host accepts a plugin when its major equals the host's and its minor is not newer.
 *  - A minor may only append: new fields at the end of a struct, new services at the end of
 *    the host table, new flags, new enum values the plugin may ignore. Every extensible
 *    struct starts with struct_size: the writer sets it to the size it knows, the reader
 *    never touches bytes beyond it (pdrnav_has_field() below tests that).
 *  - Anything else (removing, reordering, changing a type or a meaning) needs a new major.
 *  - Frozen forever: the entry point's name and signature, and the first three fields of
 *    the descriptor (struct_size, abi_major, abi_minor), so any host can read any version.
 *
 * Memory
 *  - The descriptor and every string it points to are static in the plugin and must stay
 *    valid while the library is loaded.
 *  - Inputs (footfall, samples, host table) are owned by the host. Footfall and samples
 *    are valid only during the call; the host table and strings it returns stay valid until
 *    destroy() returns. Never keep a pointer into an input past the call.
 *  - The output struct is host-owned, zeroed by the host before each call; the plugin fills
 *    it in place (fixed arrays, no allocation crosses the boundary).
 *  - The instance is owned by the plugin: create() allocates it, destroy() frees it.
 */
#ifndef PDRNAV_SDK_PLUGIN_ABI_H
#define PDRNAV_SDK_PLUGIN_ABI_H

#include <stddef.h>
#include <stdint.h>

#define PDRNAV_ABI_MAJOR 1
#define PDRNAV_ABI_MINOR 5 /* 1.1: site_field and config_path services, pdrnav_footfall.fused_heading_absolute; 1.2: per-sample attitude and stance; 1.3: plugin kinds, context classifiers; 1.4: pdrnav_footfall.gyro_bias_covariance; 1.5: aid_output service */

/* The one exported symbol. */
#define PDRNAV_PLUGIN_ENTRY_NAME "pdrnav_plugin_entry"

#if defined(__GNUC__)
#define PDRNAV_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define PDRNAV_PLUGIN_EXPORT
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* True when a struct written with size struct_size contains the whole of field f. */
#define pdrnav_has_field(ptr, type, f) \
  ((ptr)->struct_size >= offsetof(type, f) + sizeof(((const type*)0)->f))

/* Return codes of the calls. On an error, log why (host->log at PDRNAV_LOG_ERROR) first:
 * the host puts the last error message into the exception it raises. */
#define PDRNAV_OK 0
#define PDRNAV_ERROR 1

/* Log levels. */
#define PDRNAV_LOG_TRACE 0
#define PDRNAV_LOG_DEBUG 1
#define PDRNAV_LOG_INFO 2
#define PDRNAV_LOG_WARNING 3
#define PDRNAV_LOG_ERROR 4

/* Results of the config services. */
#define PDRNAV_CONFIG_FOUND 0
#define PDRNAV_CONFIG_ABSENT 1     /* key not in the instance's params (or null) */
#define PDRNAV_CONFIG_WRONG_TYPE 2 /* present but not of the asked type; the host keeps the
                                      FILE:LINE message for its error report */

/* Output kinds. */
#define PDRNAV_OUTPUT_NONE 0               /* nothing to say at this footfall */
#define PDRNAV_OUTPUT_ABSOLUTE_HEADING 1   /* heading_rad is a compass heading */
#define PDRNAV_OUTPUT_HEADING_CORRECTION 2 /* heading_rad is added to the PDR heading */

/* Output flags. Bits 0-15 are defined here (new ones only in a minor); bits 16-31 are the
 * plugin's own and are passed through for logging. */
#define PDRNAV_FLAG_DISTURBED (1u << 0)     /* the reference is disturbed (e.g. magnetic) */
#define PDRNAV_FLAG_CALIBRATING (1u << 1)   /* still learning; output may be none */
#define PDRNAV_FLAG_NOT_READY (1u << 2)     /* not initialised yet (no seed, no fix) */
#define PDRNAV_FLAG_DEGRADED (1u << 3)      /* usable but worse than nominal */
#define PDRNAV_FLAG_REJECTED (1u << 4)      /* a measurement was rejected as an outlier */
#define PDRNAV_FLAG_PLUGIN_FIRST (1u << 16) /* first plugin-private bit */

#define PDRNAV_STATUS_SIZE 128    /* bytes, including the terminating NUL */
#define PDRNAV_MAX_VALUES 16      /* named numbers per output */
#define PDRNAV_VALUE_NAME_SIZE 32 /* bytes, including the terminating NUL */

/* The deployment site's reference geomagnetic field (ABI 1.1), from the host's IGRF-14 model
 * at the configured site and date (config `site:`, or `pdrnav run --site`). SI like the
 * rest: uT and radians. World frame ENU, so the field vector is (east, north, up). */
typedef struct pdrnav_site_field {
  uint32_t struct_size;      /* set by the caller to the size it knows; the host fills no more */
  uint32_t reserved0;
  double latitude_deg;       /* WGS84 */
  double longitude_deg;
  double altitude_m;         /* above the ellipsoid */
  double decimal_year;       /* e.g. 2025.75 */
  double declination_rad;    /* D: magnetic north east of true north */
  double inclination_rad;    /* I: dip, positive below the horizon */
  double total_uT;           /* F */
  double horizontal_uT;      /* H */
  double field_enu_uT[3];    /* (east, north, up) */
} pdrnav_site_field;

/* Defined below (what an instance says at a footfall); named here for the aid_output service. */
struct pdrnav_heading_output;

/* Opaque plugin instance. */
typedef struct pdrnav_instance pdrnav_instance;

/* Services the host hands to create(). Every function takes host_context as its first
 * argument. Call them only from inside a call the host made (create, seed, set_active,
 * on_footfall, classify, destroy), on that thread. Services added in a later minor are appended
 * under a comment naming that minor: test pdrnav_has_field() before calling one. */
typedef struct pdrnav_host_services {
  uint32_t struct_size;
  uint32_t abi_major; /* the host's ABI */
  uint32_t abi_minor;
  uint32_t reserved0;
  void* host_context;
  const char* instance_name; /* e.g. "mag"; valid until destroy() returns */

  /* --- ABI 1.0 --- */
  /* One line, no trailing newline needed. */
  void (*log)(void* host_context, int32_t level, const char* message);
  /* Typed access to the instance's params section. key is a name in that section, or a
   * dotted path into nested maps ("model.order"). */
  int32_t (*config_number)(void* host_context, const char* key, double* value);
  /* *value points to host memory valid until destroy() returns. */
  int32_t (*config_text)(void* host_context, const char* key, const char** value);
  int32_t (*config_boolean)(void* host_context, const char* key, int32_t* value);
  /* Data time (s, the log's time base) of the footfall being processed; NaN before the
   * first footfall. There is no wall clock: replays must give the same result. */
  double (*data_time)(void* host_context);
  /* The instance's current state for people ("calibrating 40 %"), shown until replaced;
   * flags as in the output. */
  void (*report_status)(void* host_context, uint32_t flags, const char* status);

  /* --- ABI 1.1 --- */
  /* The site's reference field: PDRNAV_CONFIG_FOUND and *out filled when the deployment names
   * a site, PDRNAV_CONFIG_ABSENT (and *out untouched) when it does not. Constant for a run. */
  int32_t (*site_field)(void* host_context, pdrnav_site_field* out);
  /* A text param holding a file path, made absolute against the directory of the config
   * file that holds it (so a deployment's files travel with its config). Results as
   * config_text. */
  int32_t (*config_path)(void* host_context, const char* key, const char** value);
  /* --- ABI 1.5 --- */
  /* What another heading-aid instance said at this footfall, for an aid that builds on its
   * measurements (HDE's straight-path mode on the magnetometer's heading). The host calls
   * the instances in the order of the deployment's aiding.instances, so only those listed
   * before the caller have spoken: PDRNAV_CONFIG_FOUND and *out filled up to
   * out->struct_size (set it first; it is kept), else PDRNAV_CONFIG_ABSENT (no such
   * instance, listed after the caller, or called outside on_footfall). A disabled instance
   * is found with kind none and its "disabled: why" status. */
  int32_t (*aid_output)(void* host_context, const char* instance_name, struct pdrnav_heading_output* out);
} pdrnav_host_services;

/* Everything the PDR core knows at a footfall (pdrnav::Footfall) plus the host's fused
 * heading. Valid during on_footfall only. */
typedef struct pdrnav_footfall {
  uint32_t struct_size;
  uint32_t stance_samples;
  uint64_t index;            /* 0, 1, 2, ... */
  double t;                  /* end of the stance, s */
  double stance_start_t;     /* first still sample of the stance, s */
  double position[3];        /* ENU from the start point, m */
  double velocity[3];        /* after the zero-velocity update, m/s */
  double attitude_wxyz[4];   /* unit quaternion body FLU -> ENU, w first */
  double step[3];            /* position change since the previous footfall, m */
  double heading_rad;        /* PDR heading, compass, [0, 2pi) */
  double heading_increment_rad; /* clockwise change since the previous footfall */
  double dt_since_last;      /* s (0 for the first footfall) */
  double turn_rate_rad_s;    /* clockwise, about the vertical, over the stride */
  double gyro_z_rad_s;       /* mean bias-corrected body z gyro over the stance */
  double accel_roll_rad;     /* tilt from the accelerometer alone (ZYX Euler) */
  double accel_pitch_rad;
  double mean_specific_force[3]; /* body, m/s^2, bias-corrected, stance mean */
  double mean_mag[3];        /* body, uT, stance mean; zero without magnetometer */
  int32_t has_mag;           /* 0 or 1 */
  uint32_t reserved0;
  double position_covariance[9]; /* m^2, row-major */
  double heading_variance;   /* PDR heading variance, rad^2 */
  double gyro_bias[3];       /* estimated, rad/s (true = measured - bias) */
  double accel_bias[3];      /* estimated, m/s^2 */
  double fused_heading_rad;  /* host's fused heading before this footfall's outputs */
  double fused_heading_variance_rad2;
  /* --- ABI 1.1 --- */
  /* 1 once an aid's absolute heading has set the fused heading; 0 while it is still relative
   * to the conventional initial heading (pdr.alignment.initial_heading_deg), whatever its
   * variance says. An absolute aid should then not trust a seed. */
  int32_t fused_heading_absolute;
  uint32_t reserved1;
  /* What the PDR filter corrected while the walker stood still (a long stop, where the zero
   * angular rate update observes the gyro bias): included in heading_increment_rad and
   * step, but drift of the PDR's past, not motion. An aid that holds its own absolute
   * heading subtracts it from the increment. */
  double rest_heading_correction_rad; /* clockwise */
  double rest_position_correction[3]; /* ENU, m */
  /* --- ABI 1.4 --- */
  /* The covariance of gyro_bias, (rad/s)^2, body, row-major. After a rest (the zero angular
   * rate update saw the bias) its vertical part says how well the PDR now knows its own drift:
   * an aid that tracks a residual drift can take that as a measurement. */
  double gyro_bias_covariance[9];
} pdrnav_footfall;

/* One raw sample, after the sensor profile (SI, body FLU). Not extended in place: a minor
 * may append fields, so walk the array with pdrnav_samples.sample_size as the stride. */
typedef struct pdrnav_imu_sample {
  double t;        /* s */
  double gyro[3];  /* rad/s, not bias-corrected */
  double accel[3]; /* specific force, m/s^2, not bias-corrected */
  double mag[3];   /* uT, zero when has_mag is 0 */
  int32_t has_mag;
  uint32_t reserved0;
  /* --- ABI 1.2 (present when pdrnav_samples.sample_size covers them) --- */
  /* The PDR's attitude after navigating this sample, body FLU -> ENU, w first: what a
   * reading taken while the foot rolls or turns is levelled and compared with. The same
   * frame as pdrnav_footfall.attitude_wxyz (relative heading until an aid makes it
   * absolute). */
  double attitude_wxyz[4];
  int32_t stance;  /* 1 if the zero-velocity detector called this sample still */
  uint32_t reserved1;
} pdrnav_imu_sample;

/* The samples since the previous footfall (up to and including this one's last stance
 * sample), as the PDR navigated them. Valid during on_footfall only. */
typedef struct pdrnav_samples {
  uint32_t struct_size;
  uint32_t sample_size; /* stride in bytes between samples, >= the v1.0 pdrnav_imu_sample */
  const pdrnav_imu_sample* data;
  uint64_t count;
} pdrnav_samples;

typedef struct pdrnav_named_value {
  char name[PDRNAV_VALUE_NAME_SIZE]; /* NUL-terminated, e.g. "dip_deg"; units in the name */
  double value;                      /* NaN means "not available" */
} pdrnav_named_value;

/* What an instance says at a footfall. The host zeroes it and sets struct_size to its own
 * size (never smaller than the plugin's, by the minor rule); the plugin writes only the
 * fields it knows. */
typedef struct pdrnav_heading_output {
  uint32_t struct_size;
  int32_t kind;          /* PDRNAV_OUTPUT_* */
  /* ABSOLUTE_HEADING: compass heading, rad. HEADING_CORRECTION: rad to add (clockwise) to
   * the PDR heading. Both must be finite when kind is not NONE. */
  double heading_rad;
  double variance_rad2;  /* of the resulting heading; finite and > 0 when kind is not NONE */
  uint32_t flags;        /* PDRNAV_FLAG_* */
  uint32_t value_count;  /* used entries of values, <= PDRNAV_MAX_VALUES */
  char status[PDRNAV_STATUS_SIZE]; /* one line for people, NUL-terminated; may be empty */
  pdrnav_named_value values[PDRNAV_MAX_VALUES];
} pdrnav_heading_output;

/* --- ABI 1.3: context classifiers --- */

/* Plugin kinds (pdrnav_plugin_descriptor.kind). A descriptor older than 1.3 is a heading aid. */
#define PDRNAV_KIND_HEADING_AID 0
#define PDRNAV_KIND_CONTEXT_CLASSIFIER 1

#define PDRNAV_CONTEXT_NAME_SIZE 32 /* bytes, including the terminating NUL */

/* What one heading-aiding instance said at this footfall, as the host took it (an output the
 * host refused as implausible, or an instance taken out of the run, reads as kind NONE). */
typedef struct pdrnav_aid_report {
  uint32_t struct_size;
  int32_t active;                       /* 1 if applied in the current context */
  const char* instance_name;            /* e.g. "mag" */
  const char* type;                     /* the plugin type, e.g. "magnetometer" */
  const pdrnav_heading_output* output;  /* this footfall's */
} pdrnav_aid_report;

/* Every aid's report at this footfall, and the host's context. Walk data with report_size as
 * the stride (a minor may append fields). Valid during classify only. */
typedef struct pdrnav_aid_reports {
  uint32_t struct_size;
  uint32_t report_size;
  const pdrnav_aid_report* data;
  uint64_t count;
  const char* current_context;  /* the context the host is in at this footfall */
  int32_t automatic;            /* 1 while the classifier's proposals are taken; 0 while an
                                   operator's command overrides them (they are still logged) */
  uint32_t reserved0;
} pdrnav_aid_reports;

/* What a classifier proposes at a footfall. Host-owned and zeroed before each call, like
 * pdrnav_heading_output. An empty context means no opinion. The host takes a proposal only
 * when its confidence reaches the deployment's contexts.min_confidence, and switches only
 * when it persists (hysteresis and dwell: docs/contexts.md). */
typedef struct pdrnav_context_proposal {
  uint32_t struct_size;
  uint32_t value_count;                   /* used entries of values, <= PDRNAV_MAX_VALUES */
  char context[PDRNAV_CONTEXT_NAME_SIZE]; /* e.g. "indoor", NUL-terminated; "" : no opinion */
  double confidence;                      /* in [0, 1] when context is set */
  char status[PDRNAV_STATUS_SIZE];        /* one line for people: why */
  pdrnav_named_value values[PDRNAV_MAX_VALUES];
} pdrnav_context_proposal;

/* The plugin's static description. Calls return PDRNAV_OK or PDRNAV_ERROR and must not
 * let an exception or a longjmp cross them. seed and set_active may be NULL (ignored). */
typedef struct pdrnav_plugin_descriptor {
  uint32_t struct_size; /* sizeof(pdrnav_plugin_descriptor) as the plugin was built */
  uint32_t abi_major;   /* PDRNAV_ABI_MAJOR as the plugin was built */
  uint32_t abi_minor;   /* PDRNAV_ABI_MINOR as the plugin was built */
  uint32_t reserved0;
  const char* name;        /* the type in configs: lower case, digits, '-', e.g. "fixed-offset";
                              the library file is pdrnav_<name with '-' as '_'>.so */
  const char* version;     /* the plugin's own version, e.g. "1.2.0" */
  const char* license;     /* SPDX identifier, e.g. "MIT" */
  const char* description; /* one line */
  const char* const* contexts; /* NULL-terminated list of contexts it is meant for
                                  ("outdoor", "indoor", "tunnel", ...); NULL or empty: any */

  /* One instance per configured entry. Return NULL on failure (after logging why). The host
   * table stays valid until destroy(instance) returns. */
  pdrnav_instance* (*create)(const pdrnav_host_services* host);
  void (*destroy)(pdrnav_instance* instance);
  /* Handover when the instance becomes active: the fused heading (compass, rad) and its
   * variance (rad^2), so an aid that tracks its own heading can start from it. */
  int32_t (*seed)(pdrnav_instance* instance, double fused_heading_rad, double variance_rad2);
  /* Active instances are applied; inactive ones still get every footfall (shadow mode). */
  int32_t (*set_active)(pdrnav_instance* instance, int32_t active);
  /* Heading aids: every footfall, in order, for every instance. NULL in a classifier. */
  int32_t (*on_footfall)(pdrnav_instance* instance, const pdrnav_footfall* footfall,
                         const pdrnav_samples* samples, pdrnav_heading_output* output);

  /* --- ABI 1.3 --- */
  uint32_t kind; /* PDRNAV_KIND_*; a classifier sets on_footfall, seed and set_active NULL */
  uint32_t reserved1;
  /* Classifiers: every footfall, after every heading aid has spoken. footfall.fused_heading_*
   * is the fused heading before this footfall's outputs. */
  int32_t (*classify)(pdrnav_instance* instance, const pdrnav_footfall* footfall, const pdrnav_samples* samples,
                      const pdrnav_aid_reports* reports, pdrnav_context_proposal* proposal);
} pdrnav_plugin_descriptor;

/* Size of the 1.0 descriptor: the least a host of any 1.x accepts. */
#define PDRNAV_DESCRIPTOR_SIZE_1_0 \
  (offsetof(pdrnav_plugin_descriptor, on_footfall) + sizeof(void (*)(void)))

typedef const pdrnav_plugin_descriptor* (*pdrnav_plugin_entry_fn)(void);

/* Declared here so a plugin's definition is checked against it. */
PDRNAV_PLUGIN_EXPORT const pdrnav_plugin_descriptor* pdrnav_plugin_entry(void);

#ifdef __cplusplus
}
#endif

#endif /* PDRNAV_SDK_PLUGIN_ABI_H */
