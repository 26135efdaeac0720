# A Kubernetes Indexed Job that tracks a whole dataset with mbtrack (docs/datasets.md): the pod
# of completion index K tracks shard K+1 of 8. The dataset and the outputs live on a shared
# volume; a retried pod redoes only its unfinished sequences (--resume).
apiVersion: batch/v1
kind: Job
metadata:
  name: mbtrack-dataset
spec:
  completions: 8
  parallelism: 8
  completionMode: Indexed
  backoffLimit: 16
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: track
          image: registry.example.org/mbtrack:latest   # an image with mbtrack built (README)
          command: ["sh", "-c"]
          args:
            - >-
              mbtrack track --manifest /data/hands/list.txt --out /data/hands/runs
              --shard $((JOB_COMPLETION_INDEX + 1))/8 --resume --threads 2 --seed 1
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: hand-datasets}
