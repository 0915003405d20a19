# The regression suite in GitLab CI: copy into .gitlab-ci.yml (portnet on the image's PATH).
portnet-test:
  script: portnet test *.pn --junit portnet-test.xml
  artifacts: {when: always, reports: {junit: portnet-test.xml}}
