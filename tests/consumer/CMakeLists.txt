# tests/consumer: configured by the consumer test
