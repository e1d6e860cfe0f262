/* A Cyclone DDS peer of the system, built from the same idl/ with idlc.
 *
 *   cyclone_peer read-status SECONDS        prints the first RobotStatus_ it reads, exits 0 (1 on timeout)
 *   cyclone_peer write-cmd ROBOT SECONDS V  publishes VelocityCommand_ for ROBOT at 10 Hz
 *
 * The domain comes from USAR_DOMAIN. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "control.h"
#include "dds/dds.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: cyclone_peer read-status SECONDS | write-cmd ROBOT SECONDS LINEAR\n");
    return 2;
  }
  const char* env = getenv("USAR_DOMAIN");
  const dds_domainid_t domain = env ? (dds_domainid_t)atoi(env) : 0;
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  int rc = 1;
  if (strcmp(argv[1], "read-status") == 0) {
    const double seconds = atof(argv[2]);
    dds_entity_t topic = dds_create_topic(participant, &usar_msgs_msg_dds__RobotStatus__desc, "rt/usar/status", NULL, NULL);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
    dds_delete_qos(qos);
    void* samples[1];
    samples[0] = usar_msgs_msg_dds__RobotStatus___alloc();
    dds_sample_info_t infos[1];
    const double deadline = now_s() + seconds;
    while (now_s() < deadline) {
      const dds_return_t n = dds_take(reader, samples, infos, 1, 1);
      if (n > 0 && infos[0].valid_data) {
        const usar_msgs_msg_dds__RobotStatus_* s = samples[0];
        printf("cyclone read status: robot_id=%s tick=%llu pose=(%.3f, %.3f, %.3f) behaviour=%s linear=%.3f\n",
               s->robot_id, (unsigned long long)s->tick, s->pose.x, s->pose.y, s->pose.theta, s->behaviour, s->linear);
        rc = 0;
        break;
      }
      dds_sleepfor(DDS_MSECS(20));
    }
    usar_msgs_msg_dds__RobotStatus__free(samples[0], DDS_FREE_ALL);
    if (rc != 0) fprintf(stderr, "no RobotStatus_ within %.1f s\n", seconds);
  } else if (strcmp(argv[1], "write-cmd") == 0 && argc >= 5) {
    const double seconds = atof(argv[3]);
    dds_entity_t topic =
        dds_create_topic(participant, &usar_msgs_msg_dds__VelocityCommand__desc, "rt/usar/cmd_vel", NULL, NULL);
    dds_qos_t* qos = dds_create_qos();
    /* The command role: reliable, keep last 1; the sim's reader requests a deadline, so offer a shorter one. */
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_deadline(qos, DDS_MSECS(100));
    dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
    dds_delete_qos(qos);
    usar_msgs_msg_dds__VelocityCommand_ cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.robot_id = argv[2];
    cmd.linear = atof(argv[4]);
    const double deadline = now_s() + seconds;
    unsigned long long k = 0;
    while (now_s() < deadline) {
      cmd.tick = k++;
      if (dds_write(writer, &cmd) < 0) fprintf(stderr, "dds_write failed\n");
      dds_sleepfor(DDS_MSECS(100));
    }
    printf("cyclone wrote %llu commands for %s\n", k, argv[2]);
    rc = 0;
  } else {
    fprintf(stderr, "unknown mode '%s'\n", argv[1]);
    rc = 2;
  }
  dds_delete(participant);
  return rc;
}
